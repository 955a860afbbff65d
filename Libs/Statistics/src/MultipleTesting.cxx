#include "pssm/Statistics/MultipleTesting.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "pssm/Common/Exceptions.h"

namespace pssm {

Vector benjaminiHochberg(const Vector& pValues) {
  const Eigen::Index m = pValues.size();
  for (Eigen::Index i = 0; i < m; ++i)
    if (!(pValues(i) >= 0 && pValues(i) <= 1))
      throw InvalidArgument("benjaminiHochberg: p-value " + std::to_string(i) + " is outside [0, 1]");
  std::vector<Eigen::Index> order(static_cast<std::size_t>(m));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  // Stable sort: ties keep input order, so the result does not depend on the sort algorithm.
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return pValues(a) < pValues(b); });
  Vector adjusted(m);
  double running = 1.0;
  for (Eigen::Index r = m; r >= 1; --r) {
    const Eigen::Index i = order[std::size_t(r - 1)];
    running = std::min(running, pValues(i) * double(m) / double(r));
    adjusted(i) = running;
  }
  return adjusted;
}

}  // namespace pssm
