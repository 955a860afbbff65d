#pragma once
// Helpers of the shape-space term tests: a reproducible random matrix and the central difference
// of a term's energy in one entry of the shape matrix (the model refitted at both points).
#include <random>

#include "pssm/Common/Types.h"
#include "pssm/Optimize/ShapeSpaceTerms.h"

namespace pssm::test {

/// r x c, entries uniform in [-1, 1), filled column by column from mt19937_64(seed).
inline Matrix randomMatrix(int r, int c, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Matrix m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = u(rng);
  return m;
}

/// (E(Y + h e_ij) - E(Y - h e_ij)) / 2h.
inline double centralDifference(ShapeSpaceTerm& term, const Matrix& Y, double alpha, Eigen::Index i, Eigen::Index j,
                                double h) {
  Matrix Yp = Y, Ym = Y;
  Yp(i, j) += h;
  Ym(i, j) -= h;
  ShapeSpaceEvaluation ep, em;
  term.evaluate(Yp, alpha, ep);
  term.evaluate(Ym, alpha, em);
  return (ep.energy - em.energy) / (2 * h);
}

}  // namespace pssm::test
