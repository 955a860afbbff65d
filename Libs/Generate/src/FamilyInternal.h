#pragma once
// Small helpers shared by the family draws (not installed).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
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
void drawFingers(const GenerateOptions& o, Random& rng, Cohort& c);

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

/// Split n points over pieces proportionally to `weights` (largest remainder; ties to the first).
inline std::vector<int> allocate(int n, const std::vector<double>& weights) {
  double total = 0;
  for (double w : weights) total += w;
  std::vector<int> counts(weights.size(), 0);
  if (!(total > 0)) return counts;
  std::vector<std::pair<double, size_t>> remainders;
  int used = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    const double exact = n * weights[i] / total;
    counts[i] = static_cast<int>(std::floor(exact));
    used += counts[i];
    remainders.push_back({-(exact - counts[i]), i});
  }
  std::stable_sort(remainders.begin(), remainders.end());
  for (size_t i = 0; used < n && i < remainders.size(); ++i, ++used) counts[remainders[i].second] += 1;
  return counts;
}

/// About n points as a grid of nu x nv cells over a w x h rectangle (nu/nv close to w/h).
inline void gridCounts(int n, double w, double h, int& nu, int& nv) {
  nu = std::max(1, static_cast<int>(std::lround(std::sqrt(n * w / h))));
  nv = std::max(1, static_cast<int>(std::lround(static_cast<double>(n) / nu)));
  if (n == 0) nu = nv = 0;
}

}  // namespace pssm::generate::detail
