// pssm-analyze's time-trend analysis on given shapes (docs/algorithms/time-models.md): the
// regression test on the leading PCA modes with known answers, the regression line, the files,
// and the mixed-effects fit when a subject repeats.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pssm/Analyze/Analysis.h"
#include "pssm/Analyze/TimeTrend.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Optimize/TimeShapeModels.h"

using namespace pssm;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("pssm-time-trend-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

AnalysisSettings quickSettings() {
  AnalysisSettings s;
  s.referenceSpecificitySamples = 20;
  s.evaluation.specificitySamples = 20;
  s.groups.parallelAnalysisPermutations = 5;
  s.groups.permutations = 2000;
  s.groups.seed = 5;
  return s;
}

/// A cohort of 2 particles in 3D from the shape matrix Y (6 x N).
AnalysisResults cohort(const Matrix& Y, const fs::path& dir) {
  AnalysisResults r;
  r.outputDir = dir.string();
  r.dims = 3;
  r.particles = 2;
  r.particlesPerDomain = {2};
  r.shapes = Y;
  for (Eigen::Index i = 0; i < Y.cols(); ++i) r.subjectNames.push_back("s" + std::to_string(i));
  return r;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return nlohmann::json::parse(s.str());
}

}  // namespace

// Scores (-3, -1, 1, 3) along x of particle 0 and (1, -1, -1, 1) along y of particle 1, t = (0, 1, 2, 4):
// by hand (ModeRegressionTest): R^2 = 17/21, F = 8.5, p = 1 - sqrt(17/21); the shape line's slope is
// (13 e_0 + e_4) / 8.75. The permutation p-value estimates the exact fraction of the 24 orderings of t
// whose F reaches 8.5.
TEST(TimeTrend, RegressionTestOnTwoModesHasTheHandComputedAnswer) {
  const fs::path dir = freshDir("hand");
  const double s1[4] = {-3, -1, 1, 3}, s2[4] = {1, -1, -1, 1}, t[4] = {0, 1, 2, 4};
  Matrix Y(6, 4);
  for (int i = 0; i < 4; ++i) {
    Y.col(i) << 10 + s1[i], 2, -1, 0.5, 7 + s2[i], 3;
  }
  AnalysisResults r = cohort(Y, dir);
  AnalysisSettings s = quickSettings();
  s.explanatory = {0, 1, 2, 4};
  s.explanatoryName = "age";
  analyzeCohort(r, s);
  const TimeTrendResult& tt = r.timeTrend;
  ASSERT_TRUE(tt.available);
  EXPECT_EQ(tt.modes, 2);
  EXPECT_NEAR(tt.rSquared, 17.0 / 21.0, 1e-12);
  EXPECT_NEAR(tt.fStatistic, 8.5, 1e-10);
  EXPECT_NEAR(tt.pParametric, 1.0 - std::sqrt(17.0 / 21.0), 1e-10);
  EXPECT_NEAR(tt.slope(0), 13.0 / 8.75, 1e-12);
  EXPECT_NEAR(tt.slope(4), 1.0 / 8.75, 1e-12);
  EXPECT_NEAR(tt.slope(1), 0.0, 1e-12);
  // The line at the mean t is the mean shape.
  EXPECT_LT((trendShape(r, 1.75) - Y.rowwise().mean()).cwiseAbs().maxCoeff(), 1e-12);
  // The exact permutation distribution: orderings of t with F >= 8.5 (R^2 by the formula above).
  std::vector<double> perm(t, t + 4);
  std::sort(perm.begin(), perm.end());
  int reach = 0, total = 0;
  do {
    const double mt = (perm[0] + perm[1] + perm[2] + perm[3]) / 4;
    double a = 0, b = 0, tt2 = 0;
    for (int i = 0; i < 4; ++i) {
      a += s1[i] * (perm[std::size_t(i)] - mt);
      b += s2[i] * (perm[std::size_t(i)] - mt);
      tt2 += (perm[std::size_t(i)] - mt) * (perm[std::size_t(i)] - mt);
    }
    const double r2 = (a * a + b * b) / tt2 / 24.0;
    reach += r2 >= 17.0 / 21.0 - 1e-12;
    ++total;
  } while (std::next_permutation(perm.begin(), perm.end()));
  const double exact = double(reach) / double(total);
  std::cout << "exact permutation p " << reach << "/" << total << " = " << exact << ", estimated " << tt.pPermutation
            << " (" << tt.permutations << " permutations)\n";
  EXPECT_EQ(tt.permutations, 2000);
  EXPECT_NEAR(tt.pPermutation, exact, 4 * std::sqrt(exact * (1 - exact) / 2000));  // binomial sd
  EXPECT_GT(tt.pPermutation, 0.0);

  const std::vector<std::string> files = writeTimeTrendFiles(r);
  EXPECT_EQ(files, (std::vector<std::string>{"regression.json"}));
  const auto j = readJson(dir / "regression.json");
  EXPECT_EQ(j.at("explanatory_variable"), "age");
  EXPECT_NEAR(j.at("r_squared").get<double>(), 17.0 / 21.0, 1e-12);
  EXPECT_NEAR(j.at("f_statistic").get<double>(), 8.5, 1e-10);
  EXPECT_NEAR(j.at("p_parametric").get<double>(), 1.0 - std::sqrt(17.0 / 21.0), 1e-10);
  EXPECT_DOUBLE_EQ(j.at("p_permutation").get<double>(), double(tt.exceed + 1) / 2001.0);
  EXPECT_EQ(j.at("permutations"), 2000);
  EXPECT_EQ(j.at("modes"), 2);
  EXPECT_NE(j.at("p_value_definition").get<std::string>().find("(B+1)/(P+1)"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "mixed_effects.json"));
  fs::remove_all(dir);
}

// 3 subjects x 2 visits (plus one subject seen once): the mixed-effects fit, its files, and
// v_epsilon = the mean over shapes of |y - fixed - random|^2 in world units.
TEST(TimeTrend, RepeatedSubjectsAddTheMixedEffectsFit) {
  const fs::path dir = freshDir("mixed");
  const std::vector<std::string> ids = {"a", "b", "a", "c", "b", "c", "d"};
  const std::vector<double> t = {0, 0.5, 1, 0.2, 2, 1.4, 1};
  const double offset[4] = {0.3, -0.2, 0.1, 0.0}, growth[4] = {1.1, 0.9, 1.0, 1.0};
  Matrix Y(6, 7);
  for (int n = 0; n < 7; ++n) {
    const int i = ids[std::size_t(n)][0] - 'a';
    const double noise = 0.01 * std::sin(3.0 * n + 1);
    Y.col(n) << 5 + offset[i] + growth[i] * t[std::size_t(n)] + noise, 1 + 0.5 * t[std::size_t(n)], -2 + noise, 0.3,
        4 - 0.2 * offset[i] * t[std::size_t(n)], 2 + 0.05 * std::cos(2.0 * n);
  }
  AnalysisResults r = cohort(Y, dir);
  AnalysisSettings s = quickSettings();
  s.explanatory = t;
  s.subjectIds = ids;
  analyzeCohort(r, s);
  const TimeTrendResult& tt = r.timeTrend;
  ASSERT_TRUE(tt.mixedEffects);
  EXPECT_EQ(tt.subjects, (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_EQ(tt.subjectOfShape, (std::vector<int>{0, 1, 0, 2, 1, 2, 3}));
  const MixedEffectsShapeModel& me = *tt.mixedEffects;
  double v = 0;
  for (int n = 0; n < 7; ++n) {
    const int i = tt.subjectOfShape[std::size_t(n)];
    const Vector fit = trendShape(r, t[std::size_t(n)], i);
    EXPECT_LT((fit - (me.fixedIntercept() + me.randomIntercepts().col(i) +
                      t[std::size_t(n)] * (me.fixedSlope() + me.randomSlopes().col(i))))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    v += (Y.col(n) - fit).squaredNorm() / 7.0;
  }
  EXPECT_NEAR(me.vEpsilon(), v, 1e-12 * std::max(1.0, v));
  // the population trend: x of particle 0 grows by about 1 per unit t
  EXPECT_NEAR(me.fixedSlope()(0), 1.0, 0.1);
  const std::vector<std::string> files = writeTimeTrendFiles(r);
  for (const char* f : {"regression.json", "mixed_effects.json", "slope", "intercept", "sloperand", "interceptrand"})
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
  const auto j = readJson(dir / "mixed_effects.json");
  EXPECT_EQ(j.at("subjects"), nlohmann::json::array({"a", "b", "c", "d"}));
  EXPECT_NEAR(j.at("v_epsilon").get<double>(), v, 1e-12 * std::max(1.0, v));
  EXPECT_EQ(j.at("random_effects").at("c").at("slope").size(), 2u);
  EXPECT_EQ(readJson(dir / "regression.json").at("mixed_effects"), "mixed_effects.json");
  // every shape its own subject: no mixed-effects fit
  AnalysisResults r2 = cohort(Y, dir);
  s.subjectIds = {"1", "2", "3", "4", "5", "6", "7"};
  analyzeCohort(r2, s);
  EXPECT_TRUE(r2.timeTrend.available);
  EXPECT_FALSE(r2.timeTrend.mixedEffects);
  fs::remove_all(dir);
}
