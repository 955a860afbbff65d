#include "pssm/Analyze/TimeTrend.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Optimize/TimeModelOutputs.h"
#include "pssm/Optimize/TimeShapeModels.h"
#include "pssm/Statistics/ModeRegression.h"
#include "pssm/Statistics/Regression.h"

namespace fs = std::filesystem;

namespace pssm {
namespace {

using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json array(const Vector& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v(i)));
  return a;
}

}  // namespace

void computeTimeTrend(AnalysisResults& r, const AnalysisSettings& s) {
  r.timeTrend = TimeTrendResult();
  if (s.explanatory.empty()) return;
  const Eigen::Index N = r.shapes.cols();
  TimeTrendResult& tt = r.timeTrend;
  tt.variable = s.explanatoryName.empty() ? std::string("explanatory_variable") : s.explanatoryName;
  if (Eigen::Index(s.explanatory.size()) != N)
    throw InvalidArgument(tt.variable + ": " + std::to_string(s.explanatory.size()) + " values for " +
                          std::to_string(N) + " shapes (one per shape)");
  tt.t = Eigen::Map<const Vector>(s.explanatory.data(), N);
  log::info("regression test on " + tt.variable + " (" + std::to_string(s.regressionModes) + " PCA modes, " +
            std::to_string(s.groups.permutations) + " permutations)");
  const ModeRegressionResult fit = modeRegression(r.shapes, tt.t, s.regressionModes);
  const PermutationOptions po{s.groups.permutations, s.groups.seed};
  const ModePermutationTest perm = modeRegressionPermutationTest(fit, tt.t, po);
  tt.modesRequested = s.regressionModes;
  tt.modes = fit.modes;
  tt.rSquared = fit.rSquared;
  tt.fStatistic = fit.fStatistic;
  tt.pParametric = fit.pParametric;
  tt.pPermutation = perm.pValue;
  tt.permutations = perm.permutations;
  tt.exceed = perm.exceed;
  tt.nullMin = perm.nullMin;
  tt.nullMax = perm.nullMax;
  tt.seed = po.seed;
  tt.scores = fit.scores;
  tt.scoreIntercept = fit.intercept;
  tt.scoreSlope = fit.slope;
  const RegressionResult line = shapeRegression(r.shapes, tt.t, {0, po.seed});
  tt.intercept = line.intercept;
  tt.slope = line.slope;
  tt.available = true;

  if (s.subjectIds.empty()) return;
  if (Eigen::Index(s.subjectIds.size()) != N)
    throw InvalidArgument(std::to_string(s.subjectIds.size()) + " subject ids for " + std::to_string(N) + " shapes");
  std::map<std::string, int> index;
  for (const auto& id : s.subjectIds) {
    const auto [it, fresh] = index.emplace(id, int(tt.subjects.size()));
    if (fresh) tt.subjects.push_back(id);
    tt.subjectOfShape.push_back(it->second);
  }
  if (tt.subjects.size() == std::size_t(N)) return;  // every shape its own subject: cross-sectional
  MixedEffectsOptions mo;
  mo.iterations = s.mixedEffectsIterations;
  mo.tolerance = s.mixedEffectsTolerance;
  log::info("mixed-effects fit: " + std::to_string(tt.subjects.size()) + " subjects, " + std::to_string(N) +
            " shapes");
  auto model = std::make_shared<MixedEffectsShapeModel>(tt.t, s.subjectIds, mo);
  Matrix R;
  model->residuals(r.shapes, R);
  tt.mixedEffects = model;
}

std::vector<std::string> writeTimeTrendFiles(const AnalysisResults& r) {
  const TimeTrendResult& tt = r.timeTrend;
  if (!tt.available) return {};
  const fs::path dir = r.outputDir.empty() ? fs::current_path() : fs::path(r.outputDir);
  fs::create_directories(dir);
  Json j = {{"explanatory_variable", tt.variable},
            {"values", array(tt.t)},
            {"shapes", r.subjectNames},
            {"test", "regression of the leading PCA mode scores of the shapes (world particles as read) on the "
                     "explanatory variable"},
            {"modes_requested", tt.modesRequested},
            {"modes", tt.modes},
            {"r_squared", number(tt.rSquared)},
            {"f_statistic", number(tt.fStatistic)},
            {"f_degrees_of_freedom", {1, int(tt.t.size()) - 2}},
            {"p_parametric", number(tt.pParametric)},
            {"p_permutation", number(tt.pPermutation)},
            {"permutations", tt.permutations},
            {"permutations_exceeding", tt.exceed},
            {"null_min", number(tt.nullMin)},
            {"null_max", number(tt.nullMax)},
            {"seed", tt.seed},
            {"statistic_definition",
             "r_squared = 1 - sum_k SS_err,k / sum_k SS_tot,k over the score columns k = 1..modes of the least-squares "
             "lines score_k = a_k + b_k t; f_statistic = (r_squared/(m-1)) / ((1-r_squared)/(n-m)) with m = 2 and n "
             "shapes (dissertation ch. 3 eq. 6, 7); p_parametric = P(F(1, n-2) >= f_statistic)"},
            {"p_value_definition",
             "p_permutation = (B+1)/(P+1): P permutations of the explanatory values against the fixed scores "
             "(permutation k shuffles the shape indices with Random(deriveSeed(seed, k)), Fisher-Yates), B = number "
             "of them whose F >= the observed F (relative tolerance 1e-10)"},
            {"score_intercept", array(tt.scoreIntercept)},
            {"score_slope", array(tt.scoreSlope)}};
  if (tt.mixedEffects) j["mixed_effects"] = "mixed_effects.json";
  const std::string text = j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  writeFileAtomically((dir / "regression.json").string(), [&](std::ostream& o) { o << text; });
  std::vector<std::string> names{"regression.json"};
  if (tt.mixedEffects) {
    FittedShapeModel fit;
    fit.model = std::const_pointer_cast<MixedEffectsShapeModel>(tt.mixedEffects);
    fit.shapes = r.shapes;
    TimeModelOutputInfo info;
    info.outputDir = dir.string();
    info.shapeNames = r.subjectNames;
    info.particlesPerDomain = r.particlesPerDomain;
    info.dimension = r.dims;
    info.unit = 1.0;
    for (const auto& path : writeTimeModelOutputs(fit, info)) names.push_back(fs::path(path).filename().string());
  }
  return names;
}

Vector trendShape(const AnalysisResults& r, double t, int subject) {
  const TimeTrendResult& tt = r.timeTrend;
  if (!tt.mixedEffects) {
    if (subject >= 0) throw InvalidArgument("trendShape: no mixed-effects fit, so no subject trends");
    return tt.intercept + t * tt.slope;
  }
  const MixedEffectsShapeModel& me = *tt.mixedEffects;
  Vector a = me.fixedIntercept(), b = me.fixedSlope();
  if (subject >= 0) {
    if (subject >= int(tt.subjects.size()))
      throw InvalidArgument("trendShape: subject " + std::to_string(subject) + " of " +
                            std::to_string(tt.subjects.size()));
    a += me.randomIntercepts().col(subject);
    b += me.randomSlopes().col(subject);
  }
  return a + t * b;
}

}  // namespace pssm
