#pragma once
// Synthetic analysis results for the report/reconstruction tests: ellipsoid particle shapes whose
// radii vary along planted modes, two groups differing in one radius. The PCA fields are computed
// from the shapes; the evaluation curves and test statistics are made-up but finite test inputs
// (the report only displays them).
#include "pssm/Analyze/AnalysisResults.h"

namespace pssm::reporttest {

/// `n` subjects, `m` particles each (Fibonacci points on ellipsoids around radii 20, 15, 10).
AnalysisResults syntheticEllipsoidResults(int n = 12, int m = 200, bool groups = true);

/// Points on the unit sphere, evenly spread (Fibonacci lattice), m x 3.
PointMatrix fibonacciSphere(int m);

}  // namespace pssm::reporttest
