#pragma once
// Small helpers shared by the family draws (not installed).
#include <string>
#include <vector>

#include "pssm/Common/Exceptions.h"
#include "pssm/Generate/Cohort.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Statistics/Random.h"

namespace pssm::generate {

// Family draws (one file each); they fill shapes, valueColumns, summary. Used by drawCohort.
void drawSpheresOrEllipsoids(const GenerateOptions& o, Random& rng, Cohort& c);
void drawTori(const GenerateOptions& o, Random& rng, Cohort& c);
void drawLongitudinalTori(const GenerateOptions& o, Random& rng, Cohort& c);
void drawBoxBumps(const GenerateOptions& o, Random& rng, Cohort& c);
void drawCoffeeBeans(const GenerateOptions& o, Random& rng, Cohort& c);

}  // namespace pssm::generate

namespace pssm::generate::detail {

/// U[lo, hi) from one draw.
inline double uniform(Random& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); }
/// N(mean, sd) (Box-Muller, pairs cached by Random).
inline double normal(Random& rng, double mean, double sd) { return mean + sd * rng.normal(); }
/// Uniform integer in [lo, hi].
inline int uniformInt(Random& rng, int lo, int hi) {
  return lo + static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(hi - lo) + 1));
}


template <unsigned D>
Point<D> centerOf(const GenerateOptions& o) {
  Point<D> c = Point<D>::Zero();
  for (unsigned a = 0; a < D && a < o.center.size(); ++a) c[a] = o.center[a];
  return c;
}

/// Entry `k` of the per-group block of `width` values for group g (one block = all groups).
inline double groupValue(const std::vector<double>& v, int g, int width, int k) {
  const size_t blocks = v.size() / static_cast<size_t>(width);
  const size_t b = blocks <= 1 ? 0 : static_cast<size_t>(g);
  return v[b * static_cast<size_t>(width) + static_cast<size_t>(k)];
}

inline std::string num(double v) { return formatDouble(v); }

}  // namespace pssm::generate::detail
