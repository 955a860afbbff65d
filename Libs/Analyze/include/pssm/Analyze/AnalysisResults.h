#pragma once
// Everything pssm-analyze computes, as plain data: the contract between the numerical core
// (PCA, evaluation, group tests) and its consumers (reconstruction, plots, HTML report, tables).
// Eigen only: no VTK or ITK types here.
//
// Shape-vector layout (shapes, mean, modes, meanA/meanB, ldaDirection): one column per shape of
// length D = dims * particles; particle j of the whole shape occupies entries dims*j .. dims*j+dims-1
// (x y z interleaved), and the domains of a multi-domain shape follow one another
// (domain 0's particles, then domain 1's, ...; counts in particlesPerDomain).
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pssm/Analyze/CorrespondenceError.h"
#include "pssm/Common/Types.h"

namespace pssm {

/// One evaluation definition's curves over the number of modes k = 1..N-1 (entry k-1).
/// All vectors have the same length as `modes`; every value is finite.
struct EvaluationCurves {
  std::string definition;  ///< "reference" or "standard" (docs/algorithms/evaluation.md)
  std::vector<int> modes;  ///< 1..N-1
  Vector compactness, compactnessSe;
  Vector generalization, generalizationSe;
  Vector specificity, specificitySe;
};

/// Two-group comparison A vs B; differences are B - A.
struct GroupComparison {
  std::string groupA, groupB;  ///< group labels as in AnalysisResults::groupNames
  int countA = 0, countB = 0;  ///< members of each group
  Vector meanA, meanB;         ///< D: group mean shapes

  PointMatrix meanDifference;  ///< particles x dims: per-particle meanB - meanA
  Vector differenceMagnitude;  ///< particles: |meanB - meanA| per particle
  /// particles: (meanB - meanA) . n, n the unit outward normal at the particle of the pooled
  /// mean shape (AnalysisResults::meanNormals). Empty when no normals are available.
  Vector normalDisplacement;

  Vector particleT2;          ///< particles: per-particle two-sample Hotelling T^2 (dims variables)
  Vector particlePValues;     ///< particles: raw permutation p-values of particleT2
  Vector particlePValuesFdr;  ///< particles: Benjamini-Hochberg adjusted particlePValues

  int modesUsed = 0;               ///< PCA modes in the global test (parallel analysis, >= 1)
  double hotellingT2 = 0;          ///< two-sample T^2 on the first modesUsed PCA scores
  double fStatistic = 0;           ///< F = (nA+nB-p-1)/(p(nA+nB-2)) T^2
  int fDf1 = 0, fDf2 = 0;          ///< F degrees of freedom p, nA+nB-p-1
  double fPValue = 1;              ///< parametric p-value from F(fDf1, fDf2)
  double permutationPValue = 1;    ///< (B+1)/(P+1), B permuted T^2 >= observed
  int permutations = 0;            ///< P
  double permutationPValueAdjusted = 1;  ///< across all pairs (pairCorrection); = raw for 2 groups

  Vector ldaDirection;         ///< D: unit linear discriminant direction mapped to shape space
  PointMatrix ldaDisplacement; ///< particles x dims: ldaDirection reshaped (per-particle vectors)
};

/// Ordinary least-squares regression of the shapes on one numeric covariate (Regression.h).
struct CovariateRegression {
  std::string covariate;     ///< name in AnalysisResults::covariateNames
  Vector intercept, slope;   ///< D: shape at covariate 0, shape change per unit of the covariate
  double rSquared = 0;       ///< over all coordinates
  double fStatistic = 0;     ///< R^2 / ((1 - R^2) / (N - 2))
  double permutationPValue = 1;  ///< (B+1)/(P+1), covariate values permuted
  int permutations = 0;
};

class MixedEffectsShapeModel;  // pssm/Optimize/TimeShapeModels.h

/// The time-trend analysis of one explanatory variable t (docs/algorithms/time-models.md,
/// "pssm-analyze on given particles"): the regression test on the leading PCA modes
/// (ModeRegression.h), the regression line of the whole shape, and with repeated subjects the
/// linear mixed-effects fit. All in world units (the particles as read).
struct TimeTrendResult {
  bool available = false;
  std::string variable;  ///< the column name, or "explanatory_variable"
  Vector t;              ///< N

  int modesRequested = 2;
  int modes = 0;              ///< PCA modes used (<= modesRequested)
  double rSquared = 0;        ///< of the mode scores on t (eq. 7 over the modes)
  double fStatistic = 0;      ///< eq. 6, m = 2
  double pParametric = 1;     ///< F(1, N - 2) upper tail
  double pPermutation = 1;    ///< (B + 1) / (P + 1)
  int permutations = 0;       ///< P
  int exceed = 0;             ///< B
  double nullMin = 0, nullMax = 0;  ///< range of the permuted F
  std::uint64_t seed = 1;
  Matrix scores;              ///< N x modes
  Vector scoreIntercept, scoreSlope;  ///< modes: score_k ~ a_k + b_k t

  Vector intercept, slope;  ///< D: the least-squares shape line x(t) = intercept + slope t

  /// Subjects (distinct ids in order of first appearance) and each shape's index into them; empty
  /// without a subject column.
  std::vector<std::string> subjects;
  std::vector<int> subjectOfShape;
  /// The mixed-effects fit on the shapes (rows = coordinates) when a subject id repeats, else null.
  std::shared_ptr<const MixedEffectsShapeModel> mixedEffects;
};

struct AnalysisResults {
  std::string outputDir;  ///< where every output goes (exists when results are handed on)

  // ---- input description
  int dims = 3;                         ///< coordinates per particle (2 or 3)
  int particles = 0;                    ///< M: particles per shape, all domains together
  int domainsPerShape = 1;
  std::vector<int> particlesPerDomain;  ///< size domainsPerShape, sums to particles
  std::vector<std::string> subjectNames;  ///< N: short names (file stem of the first domain)
  std::vector<std::string> subjectFiles;  ///< N * domainsPerShape particle files, as read
  std::vector<std::string> meshFiles;     ///< optional: one surface per subject (N * domains) or empty
  std::string templateMesh;               ///< optional: template surface for reconstruction, or ""

  Matrix shapes;  ///< D x N, one column per shape (world particles)

  // ---- PCA (eigenvalues lambda = s^2/(N-1), descending; K = number of non-degenerate modes <= N-1)
  Vector mean;                ///< D
  Vector eigenvalues;         ///< K
  Vector explainedVariance;   ///< K: lambda_i / sum(lambda)
  Vector cumulativeVariance;  ///< K: running sum of explainedVariance
  Matrix modes;               ///< D x K, orthonormal columns
  Matrix scores;              ///< N x K: modes^T (x_n - mean)
  std::vector<double> modeSigmas;  ///< multiples of sqrt(lambda) written as mode shapes, e.g. -2 -1 1 2

  /// particles x dims unit outward normals of the mean shape, or empty (then no normal displacement).
  PointMatrix meanNormals;

  // ---- groups and covariates (all optional)
  std::vector<std::string> groupLabels;  ///< N labels, or empty when no groups were given
  std::vector<std::string> groupNames;   ///< distinct labels in order of first appearance
  std::vector<std::string> covariateNames;  ///< numeric covariate columns (e.g. "age")
  Matrix covariates;                        ///< N x covariateNames.size(), or empty
  std::vector<CovariateRegression> regressions;  ///< one per non-constant covariate
  TimeTrendResult timeTrend;                     ///< available when an explanatory variable was given

  // ---- evaluation
  EvaluationCurves evaluationReference;  ///< definition "reference" (reference ShapeEvaluation)
  EvaluationCurves evaluationStandard;   ///< definition "standard" (Davies/Styner)
  std::string evaluationPrimary = "standard";  ///< the definition the user chose to show first

  // ---- group tests
  int parallelAnalysisModes = 0;  ///< modes kept by Horn's parallel analysis (0 when not run)
  Vector parallelAnalysisThreshold;  ///< K: 95th percentile of permuted-data eigenvalues
  std::string pairCorrection;     ///< "none" (2 groups) or "fdr_bh" (Benjamini-Hochberg across pairs)
  std::vector<GroupComparison> groupComparisons;  ///< one per pair of groups, in groupNames order

  // ---- correspondence error against ground truth (optional; available = false when not given)
  CorrespondenceErrorResult correspondenceError;

  // ---- helpers (layout above)
  /// Shape vector (length D) as particles x dims rows.
  PointMatrix toPoints(const Vector& shape) const {
    PointMatrix p(particles, dims);
    for (int j = 0; j < particles; ++j)
      for (int d = 0; d < dims; ++d) p(j, d) = shape(Eigen::Index(dims) * j + d);
    return p;
  }
  /// mean + sigma * sqrt(lambda_mode) * mode vector (mode 0-based).
  Vector modeShape(int mode, double sigma) const {
    return mean + sigma * std::sqrt(eigenvalues(mode)) * modes.col(mode);
  }
};

}  // namespace pssm
