#include "pssm/Analyze/Analysis.h"

#include <algorithm>
#include <filesystem>
#include <string>

#include "pssm/Analyze/CorrespondenceError.h"
#include "pssm/Analyze/Reconstruction.h"
#include "pssm/Analyze/TimeTrend.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Statistics/PCA.h"
#include "pssm/Statistics/Random.h"
#include "pssm/Statistics/Regression.h"

namespace pssm {
namespace {

std::string stemOf(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Normals of the mean shape from its reconstructed surface (template warped to the mean); empty
// when no surface can be reconstructed (2D, no usable template): then no normal displacement.
PointMatrix meanShapeNormals(const AnalysisResults& r) {
  if (r.dims != 3) return PointMatrix();
  try {
    const SurfaceReconstructor reconstructor(r, ReconstructionOptions{});
    if (!reconstructor.available()) {
      log::info("no mean surface (" + reconstructor.note() + "): normal displacements are not computed");
      return PointMatrix();
    }
    const TriangleMesh mean = reconstructor.shape(r.mean);
    return normalsAtNearestVertices(mean.V, mean.F, r.toPoints(r.mean));
  } catch (const Error& e) {
    log::warning(std::string("mean surface for normals failed: ") + e.what() + "; normal displacements are not computed");
    return PointMatrix();
  }
}

}  // namespace

AnalysisResults runAnalysis(const AnalysisSettings& s) {
  const std::string where = s.source.empty() ? std::string("the analysis") : s.source;
  if (s.domainsPerShape < 1) throw InvalidArgument(where + ": domains_per_shape must be >= 1");
  if (s.pointFiles.size() % std::size_t(s.domainsPerShape) != 0)
    throw InvalidArgument(where + ": " + std::to_string(s.pointFiles.size()) +
                          " point files are not a multiple of domains_per_shape = " + std::to_string(s.domainsPerShape));
  const std::size_t dps = std::size_t(s.domainsPerShape);
  const std::size_t N = s.pointFiles.size() / dps;
  if (N < 3)
    throw InvalidArgument(where + ": need at least 3 shapes for an analysis, point_files lists " + std::to_string(N));

  AnalysisResults r;
  r.outputDir = s.outputDir;
  r.domainsPerShape = s.domainsPerShape;
  r.subjectFiles = s.pointFiles;
  r.meshFiles = s.meshFiles;
  r.templateMesh = s.templateMesh;
  r.dims = int(readParticles(s.pointFiles.front(), 0).cols());
  std::vector<std::vector<PointMatrix>> perDomain(dps);
  for (std::size_t d = 0; d < dps; ++d) {
    std::vector<std::string> files;
    for (std::size_t i = 0; i < N; ++i) files.push_back(s.pointFiles[i * dps + d]);
    perDomain[d] = readParticleSet(files, r.dims);  // same count per domain, no NaN, right dimension
    r.particlesPerDomain.push_back(int(perDomain[d].front().rows()));
  }
  r.particles = 0;
  for (int m : r.particlesPerDomain) r.particles += m;
  r.shapes.resize(Eigen::Index(r.dims) * r.particles, Eigen::Index(N));
  for (std::size_t i = 0; i < N; ++i) {
    Eigen::Index row = 0;
    for (std::size_t d = 0; d < dps; ++d) {
      const PointMatrix& p = perDomain[d][i];
      for (Eigen::Index j = 0; j < p.rows(); ++j)
        for (int c = 0; c < r.dims; ++c) r.shapes(row++, Eigen::Index(i)) = p(j, c);
    }
    r.subjectNames.push_back(stemOf(s.pointFiles[i * dps]));
  }

  if (!s.groundTruthFiles.empty()) {
    // Before the long computations, so bad ground-truth input fails at once.
    if (dps != 1)
      throw InvalidArgument(where + ": ground_truth_files needs domains_per_shape = 1 (one ground-truth file per shape)");
    const std::vector<std::string>& compared = s.groundTruthPointFiles.empty() ? s.pointFiles : s.groundTruthPointFiles;
    log::info("correspondence error against " + std::to_string(s.groundTruthFiles.size()) + " ground-truth files");
    r.correspondenceError = correspondenceErrorFromFiles(compared, s.groundTruthFiles, s.groundTruthTransforms, r.dims);
    r.correspondenceError.subjectNames.clear();
    for (std::size_t i = 0; i < N; ++i) r.correspondenceError.subjectNames.push_back(stemOf(s.pointFiles[i]));
    log::info(correspondenceErrorSummary(r.correspondenceError));
  }

  if (!s.groupLabels.empty()) {
    if (s.groupLabels.size() != N)
      throw InvalidArgument(where + ": " + std::to_string(s.groupLabels.size()) + " group ids for " +
                            std::to_string(N) + " shapes (one id per shape, in point_files order)");
    r.groupLabels = s.groupLabels;
  }
  if (s.covariates.size() > 0 || !s.covariateNames.empty()) {
    if (s.covariates.rows() != Eigen::Index(N) || s.covariates.cols() != Eigen::Index(s.covariateNames.size()))
      throw InvalidArgument(where + ": the covariates table does not have one row per shape");
    r.covariateNames = s.covariateNames;
    r.covariates = s.covariates;
  }
  if (!s.explanatory.empty() && s.explanatory.size() != N)
    throw InvalidArgument(where + ": " + std::to_string(s.explanatory.size()) + " values of " +
                          (s.explanatoryName.empty() ? std::string("the explanatory variable") : s.explanatoryName) +
                          " for " + std::to_string(N) + " shapes (one per shape, in point_files order)");
  analyzeCohort(r, s);
  return r;
}

void analyzeCohort(AnalysisResults& r, const AnalysisSettings& s) {
  const Eigen::Index N = r.shapes.cols();
  if (N < 3) throw InvalidArgument("need at least 3 shapes for an analysis, got " + std::to_string(N));
  r.groupNames.clear();
  for (const auto& g : r.groupLabels)
    if (std::find(r.groupNames.begin(), r.groupNames.end(), g) == r.groupNames.end()) r.groupNames.push_back(g);
  if (r.groupNames.size() == 1) log::warning("every shape is in group '" + r.groupNames.front() + "': no group tests");

  const PcaResult pca = computePca(r.shapes);
  // Zero variance up to rounding: identical shapes still differ from their computed mean by an ulp.
  const double scale = r.shapes.cwiseAbs().maxCoeff();
  const double floor = 1e-10 * (scale > 0 ? scale : 1.0);
  if (pca.eigenvalues.size() == 0 || pca.totalVariance <= double(r.shapes.rows()) * floor * floor)
    throw InvalidArgument("all " + std::to_string(N) +
                          " shapes are identical (zero variance): there is nothing to analyse");
  r.mean = pca.mean;
  r.eigenvalues = pca.eigenvalues;
  r.modes = pca.modes;
  r.scores = pca.scores;
  r.explainedVariance = pca.eigenvalues / pca.totalVariance;
  r.cumulativeVariance.resize(r.explainedVariance.size());
  double running = 0;
  for (Eigen::Index i = 0; i < r.explainedVariance.size(); ++i) r.cumulativeVariance(i) = running += r.explainedVariance(i);
  r.modeSigmas = s.modeSigmas;
  r.evaluationPrimary = s.evaluationPrimary;

  log::info("evaluation (reference definition)");
  r.evaluationReference = evaluateReference(r.shapes, r.dims, s.referenceSpecificitySamples);
  log::info("evaluation (standard definition)");
  r.evaluationStandard = evaluateStandard(r.shapes, r.dims, s.evaluation);
  log::info("parallel analysis");
  computeParallelAnalysis(r, s.groups);
  r.meanNormals = meanShapeNormals(r);
  if (r.groupNames.size() >= 2) log::info("group tests");
  computeGroupStatistics(r, s.groups);

  r.regressions.clear();
  for (Eigen::Index c = 0; c < r.covariates.cols(); ++c) {
    const Vector t = r.covariates.col(c);
    if (!((t.array() - t.mean()).abs().maxCoeff() > 0)) {
      log::warning("covariate '" + r.covariateNames[std::size_t(c)] + "' is constant: no regression");
      continue;
    }
    log::info("regression on " + r.covariateNames[std::size_t(c)]);
    const RegressionResult reg = shapeRegression(
        r.shapes, t, {s.groups.permutations, deriveSeed(s.groups.seed, 3000017ULL + std::uint64_t(c))});
    CovariateRegression cr;
    cr.covariate = r.covariateNames[std::size_t(c)];
    cr.intercept = reg.intercept;
    cr.slope = reg.slope;
    cr.rSquared = reg.rSquared;
    cr.fStatistic = reg.fStatistic;
    cr.permutationPValue = reg.permutationPValue;
    cr.permutations = reg.permutations;
    r.regressions.push_back(std::move(cr));
  }
  computeTimeTrend(r, s);
}

}  // namespace pssm
