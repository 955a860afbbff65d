#include "pssm/Optimize/TimeModelOutputs.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/TimeShapeModels.h"

namespace fs = std::filesystem;

namespace pssm {

namespace {
using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// Row r = particle * D + k of a per-row vector, scaled: particles x D.
PointMatrix perParticle(const Vector& v, int D, double scale) {
  const Eigen::Index P = v.size() / D;
  PointMatrix out(P, D);
  for (Eigen::Index p = 0; p < P; ++p)
    for (int k = 0; k < D; ++k) out(p, k) = scale * v(p * D + k);
  return out;
}

/// Columns (one per subject) of a rows x m matrix: particles x (m * D), subject-major in a line.
PointMatrix perParticleAndSubject(const Matrix& M, int D, double scale) {
  const Eigen::Index P = M.rows() / D, m = M.cols();
  PointMatrix out(P, m * D);
  for (Eigen::Index p = 0; p < P; ++p)
    for (Eigen::Index s = 0; s < m; ++s)
      for (int k = 0; k < D; ++k) out(p, s * D + k) = scale * M(p * D + k, s);
  return out;
}

Json points(const PointMatrix& P) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index k = 0; k < P.cols(); ++k) row.push_back(number(P(i, k)));
    a.push_back(row);
  }
  return a;
}

Json values(const Vector& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v(i)));
  return a;
}

void writeJson(const std::string& path, const Json& j) {
  const std::string text = j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace

std::vector<std::string> writeTimeModelOutputs(const FittedShapeModel& fit, const TimeModelOutputInfo& info) {
  const int D = info.dimension;
  const double u = info.unit;
  if (!fit.model) throw InvalidArgument("writeTimeModelOutputs: no model");
  if (fit.shapes.rows() % D != 0)
    throw InvalidArgument("writeTimeModelOutputs: " + std::to_string(fit.shapes.rows()) +
                          " shape-matrix rows are not positions in " + std::to_string(D) + "D");
  fs::create_directories(info.outputDir);
  fs::path prefix;
  if (!info.pointsPrefix.empty()) {
    prefix = fs::path(info.pointsPrefix).is_absolute() ? fs::path(info.pointsPrefix) : fs::path(info.outputDir) / info.pointsPrefix;
    if (prefix.has_parent_path()) fs::create_directories(prefix.parent_path());
  }
  auto fileFor = [&](const std::string& what) {
    return info.pointsPrefix.empty() ? (fs::path(info.outputDir) / what).string() : prefix.string() + "." + what;
  };
  std::vector<std::string> written;
  auto writePoints = [&](const std::string& what, const PointMatrix& P) {
    writeParticles(fileFor(what), P);
    written.push_back(fileFor(what));
  };

  Json layout = {{"units", "world coordinates (the particles' _world.particles frame); slopes per unit of the "
                           "explanatory variable, variances in squared world units"},
                 {"shape_space_unit", u},
                 {"dimension", D},
                 {"particles_per_domain", info.particlesPerDomain},
                 {"row_order", "particles of domain type 0, then 1, ...; per particle its D coordinates"}};
  Json shapes = Json::array();
  for (const auto& s : info.shapeNames) shapes.push_back(s);

  if (const auto* reg = dynamic_cast<const RegressionShapeModel*>(fit.model.get())) {
    const PointMatrix slope = perParticle(reg->slope(), D, u), intercept = perParticle(reg->intercept(), D, u);
    writePoints("slope", slope);
    writePoints("intercept", intercept);
    // pooled over every coordinate (world units cancel): R^2 = 1 - SS_res / SS_tot, Ch. 3 eq. 6 with m = 2
    const Matrix centred = fit.shapes.colwise() - fit.shapes.rowwise().mean();
    const double ssTot = centred.squaredNorm(), ssRes = fit.residuals.squaredNorm();
    const double r2 = ssTot > 0 ? 1.0 - ssRes / ssTot : 0.0;
    const double n = double(fit.shapes.cols());
    Json j = {{"model", "regression"}};
    for (auto& [k, v] : layout.items()) j[k] = v;
    j["shapes"] = shapes;
    j["explanatory_variable"] = values(reg->explanatory());
    j["intercept"] = points(intercept);
    j["slope"] = points(slope);
    j["r_squared"] = number(r2);
    j["f_statistic"] = number(r2 < 1 ? r2 / (1.0 - r2) * (n - 2.0) : INFINITY);
    j["statistics_definition"] =
        "pooled over all coordinates of the final shape matrix: r_squared = 1 - SS_res/SS_tot, f_statistic = "
        "(r_squared/(m-1)) / ((1-r_squared)/(n-m)) with m = 2 parameters and n shapes (dissertation ch. 3 eq. 6)";
    const std::string path = (fs::path(info.outputDir) / "regression.json").string();
    writeJson(path, j);
    written.push_back(path);
    return written;
  }

  const auto* mixed = dynamic_cast<const MixedEffectsShapeModel*>(fit.model.get());
  if (!mixed) throw InvalidArgument("shape model '" + fit.model->name() + "' has no output files");
  const MixedEffectsShapeModel& me = *mixed;
  const PointMatrix slope = perParticle(me.fixedSlope(), D, u), intercept = perParticle(me.fixedIntercept(), D, u);
  const PointMatrix slopeRand = perParticleAndSubject(me.randomSlopes(), D, u);
  const PointMatrix interceptRand = perParticleAndSubject(me.randomIntercepts(), D, u);
  writePoints("slope", slope);
  writePoints("intercept", intercept);
  writePoints("sloperand", slopeRand);
  writePoints("interceptrand", interceptRand);
  const std::vector<std::string>& subjects = me.subjects();
  Json randomEffects = Json::object();
  for (std::size_t s = 0; s < subjects.size(); ++s) {
    PointMatrix a(slope.rows(), D), b(slope.rows(), D);
    for (Eigen::Index p = 0; p < slope.rows(); ++p)
      for (int k = 0; k < D; ++k) {
        a(p, k) = interceptRand(p, Eigen::Index(s) * D + k);
        b(p, k) = slopeRand(p, Eigen::Index(s) * D + k);
      }
    randomEffects[subjects[s]] = {{"intercept", points(a)}, {"slope", points(b)}};
  }
  const Vector sigma2 = me.residualVariance();
  const Matrix& cov = me.randomEffectsCovariance();
  Json s2 = Json::array(), dj = Json::array(), its = Json::array();
  for (Eigen::Index p = 0; p < slope.rows(); ++p) {
    Json rs = Json::array(), rd = Json::array(), ri = Json::array();
    for (int k = 0; k < D; ++k) {
      const Eigen::Index r = p * D + k;
      rs.push_back(number(u * u * sigma2(r)));
      rd.push_back({number(u * u * cov(r, 0)), number(u * u * cov(r, 1)), number(u * u * cov(r, 2))});
      ri.push_back(me.iterationsRun()[std::size_t(r)]);
    }
    s2.push_back(rs);
    dj.push_back(rd);
    its.push_back(ri);
  }
  Json subjectOfShape = Json::array();
  for (int s : me.subjectOfShape()) subjectOfShape.push_back(subjects[std::size_t(s)]);
  Json j = {{"model", "mixed_effects"}};
  for (auto& [k, v] : layout.items()) j[k] = v;
  j["shapes"] = shapes;
  j["explanatory_variable"] = values(me.explanatory());
  j["subjects"] = subjects;
  j["subject_of_shape"] = subjectOfShape;
  j["fixed_effects"] = {{"intercept", points(intercept)}, {"slope", points(slope)}};
  j["random_effects"] = randomEffects;
  j["sigma2"] = s2;
  j["D"] = dj;
  j["D_order"] = "per coordinate: D(intercept, intercept), D(intercept, slope), D(slope, slope)";
  j["v_epsilon"] = number(u * u * me.vEpsilon());
  j["em_iterations"] = its;
  const std::string path = (fs::path(info.outputDir) / "mixed_effects.json").string();
  writeJson(path, j);
  written.push_back(path);
  return written;
}

}  // namespace pssm
