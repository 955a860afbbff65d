// Unit tests of the synthetic cohort generator: F quantiles, parameter draws, statistics of the
// generating models, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "pssm/Common/Exceptions.h"
#include "pssm/Generate/Cohort.h"
#include "pssm/Generate/FDistribution.h"
#include "pssm/Generate/GenerateParameters.h"

using namespace pssm;
using namespace pssm::generate;

namespace {

GenerateOptions optionsFor(const std::string& family, const std::vector<std::pair<std::string, std::string>>& set = {}) {
  Parameters p(generateParameterTable());
  p.set("family", family);
  for (const auto& kv : set) p.set(kv.first, kv.second);
  std::vector<ParseIssue> issues;
  p.validate(issues, {});
  if (!issues.empty()) throw ParseError(issues);
  return generateOptions(p);
}

double column(const Cohort& c, const ShapeRecord& r, const std::string& name) {
  for (size_t i = 0; i < c.valueColumns.size(); ++i)
    if (c.valueColumns[i] == name) return r.values[i];
  ADD_FAILURE() << "no column " << name;
  return 0;
}

}  // namespace

TEST(FDistribution, KnownCriticalValues) {
  // tables: F(1,38) 0.95 = 4.0982, 0.99 = 7.3525; F(5,20) 0.95 = 2.7109; F(10,10) median = 1
  EXPECT_NEAR(fQuantile(0.95, 1, 38), 4.0982, 5e-4);
  EXPECT_NEAR(fQuantile(0.99, 1, 38), 7.3525, 5e-4);
  EXPECT_NEAR(fQuantile(0.95, 5, 20), 2.7109, 5e-4);
  EXPECT_NEAR(fQuantile(0.5, 10, 10), 1.0, 1e-12);
}

TEST(FDistribution, ClosedForms) {
  // F(2, d2): P(F <= f) = 1 - (1 + 2f/d2)^(-d2/2)  =>  f = d2/2 ((1-q)^(-2/d2) - 1)
  for (double d2 : {3.0, 10.0, 38.0})
    for (double q : {0.1, 0.5, 0.95, 0.999}) {
      const double exact = 0.5 * d2 * (std::pow(1 - q, -2 / d2) - 1);
      EXPECT_NEAR(fQuantile(q, 2, d2), exact, 1e-10 * std::max(1.0, exact)) << d2 << " " << q;
      EXPECT_NEAR(fCdf(exact, 2, d2), q, 1e-12);
    }
  // F(1, 1) = t_1^2 (Cauchy): quantile tan(pi q / 2)^2
  for (double q : {0.2, 0.5, 0.9}) EXPECT_NEAR(fQuantile(q, 1, 1), std::pow(std::tan(M_PI * q / 2), 2), 1e-9);
}

TEST(FDistribution, TargetR2AndBadArguments) {
  const double T = fQuantile(0.95, 1, 38);
  EXPECT_NEAR(targetR2ForPValue(0.05, 40), T / (T + 38), 1e-14);
  EXPECT_THROW(fQuantile(1.0, 1, 38), InvalidArgument);
  EXPECT_THROW(fQuantile(0.5, 0, 38), InvalidArgument);
  EXPECT_THROW(targetR2ForPValue(0.05, 2), InvalidArgument);
}

TEST(Cohort, SameSeedSameDrawsDifferentSeedDifferent) {
  for (const char* family : {"ellipsoid", "torus", "longitudinal_torus", "box_bump_2d", "box_bump_3d", "coffee_bean",
                             "fingers_2d", "fingers_3d"}) {
    const Cohort a = drawCohort(optionsFor(family, {{"seed", "7"}}));
    const Cohort b = drawCohort(optionsFor(family, {{"seed", "7"}}));
    const Cohort c = drawCohort(optionsFor(family, {{"seed", "8"}}));
    ASSERT_EQ(a.shapes.size(), b.shapes.size()) << family;
    bool allSame = true;
    for (size_t k = 0; k < a.shapes.size(); ++k) {
      EXPECT_EQ(a.shapes[k].values, b.shapes[k].values) << family;
      EXPECT_EQ(a.shapes[k].points, b.shapes[k].points) << family;
      if (k < c.shapes.size()) allSame = allSame && a.shapes[k].values == c.shapes[k].values;
    }
    EXPECT_FALSE(allSame) << family << ": seeds 7 and 8 gave the same draws";
  }
}

TEST(Cohort, EllipsoidRadiiStayInTheirGroupRanges) {
  const Cohort c = drawCohort(optionsFor("ellipsoid", {{"count", "40"}, {"groups", "2"},
                                                       {"ellipsoid_radius_min", "10 8 6 14 8 6"},
                                                       {"ellipsoid_radius_max", "12 9 7 16 9 7"}}));
  for (const auto& r : c.shapes) {
    const double lo = r.group == 0 ? 10 : 14;
    EXPECT_GE(r.values[0], lo);
    EXPECT_LT(r.values[0], lo + 2);
    EXPECT_GE(r.values[1], 8);
    EXPECT_LT(r.values[2], 7);
    EXPECT_EQ(r.group, &r - &c.shapes[0] < 20 ? 0 : 1);
  }
}

TEST(Cohort, GroundTruthPointsLieOnTheAnalyticSurface) {
  for (const char* family : {"sphere", "ellipsoid", "torus", "longitudinal_torus", "box_bump_3d", "coffee_bean"}) {
    const Cohort c = drawCohort(optionsFor(family, {{"count", "5"}, {"slots", "2"}, {"bump_range", "8 3"},
                                                    {"sphere_radii", "5 6 7 8 9"}}));
    for (const auto& r : c.shapes) {
      ASSERT_GT(r.points.rows(), 0) << family;
      for (Eigen::Index i = 0; i < r.points.rows(); ++i)
        ASSERT_NEAR(r.shape3->value(r.points.row(i).transpose()), 0.0, 1e-9) << family << " " << r.name << " " << i;
    }
  }
  const Cohort flat = drawCohort(optionsFor("box_bump_2d", {{"count", "5"}}));
  for (const auto& r : flat.shapes) {
    ASSERT_EQ(r.points.rows(), 256);
    for (Eigen::Index i = 0; i < r.points.rows(); ++i)
      ASSERT_NEAR(r.shape2->value(r.points.row(i).transpose()), 0.0, 1e-9) << r.name << " " << i;
  }
}

TEST(Cohort, CoffeeBeanLandmarks) {
  const Cohort one = drawCohort(optionsFor("coffee_bean", {{"count", "4"}}));
  const Cohort two = drawCohort(optionsFor("coffee_bean", {{"count", "4"}, {"slots", "2"}}));
  EXPECT_TRUE(one.pointsAreLandmarks);
  for (const auto& r : one.shapes) EXPECT_EQ(r.points.rows(), 3);
  for (const auto& r : two.shapes) {
    ASSERT_EQ(r.points.rows(), 7);  // 3 per slot + 1 on the ridge
    const double y1 = column(two, r, "slot_y_1"), y2 = column(two, r, "slot_y_2");
    EXPECT_LT(y1, y2);
    EXPECT_GT(r.points(6, 1), y1);  // the ridge lies between the slots
    EXPECT_LT(r.points(6, 1), y2);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(r.points(i, 1), y1);
    EXPECT_LE(std::fabs(y1), 25.0 / 3);
  }
}

TEST(Cohort, SlotWidthsFollowTheirNormalDistribution) {
  const Cohort c = drawCohort(optionsFor("coffee_bean", {{"count", "2000"}, {"slot_width_min", "0.001"}}));
  double mean = 0, sq = 0;
  for (const auto& r : c.shapes) mean += column(c, r, "slot_width_1");
  mean /= c.shapes.size();
  for (const auto& r : c.shapes) sq += std::pow(column(c, r, "slot_width_1") - mean, 2);
  EXPECT_NEAR(mean, 8.0, 0.15);  // standard error 2/sqrt(2000) = 0.045
  EXPECT_NEAR(std::sqrt(sq / (c.shapes.size() - 1)), 2.0, 0.12);
}

TEST(Cohort, ToriReachTheTargetR2) {
  // exact mode: the realized combined R^2 (equation 7) equals the F-derived target
  for (const char* p : {"0.01", "0.1"}) {
    const Cohort c = drawCohort(optionsFor("torus", {{"count", "40"}, {"p_value", p}, {"torus_exact_r2", "1"}}));
    std::vector<double> t, R, r;
    for (const auto& s : c.shapes) {
      t.push_back(s.values[0]);
      R.push_back(s.values[1]);
      r.push_back(s.values[2]);
    }
    EXPECT_NEAR(combinedR2(t, R, r), targetR2ForPValue(std::stod(p), 40), 1e-9) << p;
  }
  // expected mode: the average realized R^2 over many cohorts is near the target
  double sum = 0;
  const int cohorts = 200;
  for (int s = 0; s < cohorts; ++s) {
    const Cohort c = drawCohort(optionsFor("torus", {{"count", "40"}, {"p_value", "0.01"}, {"seed", std::to_string(s)},
                                                     {"ground_truth_points", "0"}}));
    std::vector<double> t, R, r;
    for (const auto& x : c.shapes) {
      t.push_back(x.values[0]);
      R.push_back(x.values[1]);
      r.push_back(x.values[2]);
    }
    sum += combinedR2(t, R, r);
  }
  EXPECT_NEAR(sum / cohorts, targetR2ForPValue(0.01, 40), 0.02);
}

TEST(Cohort, MixedEffectsModelStatistics) {
  // times in [2, 6]: r stays far from 0, so no individual is redrawn and the model is untruncated
  const int m = 2000;
  const Cohort c = drawCohort(optionsFor("longitudinal_torus", {{"count", std::to_string(m)}, {"ground_truth_points", "0"},
                                                                {"time_max", "6"}}));
  ASSERT_EQ(c.summary.at(0), std::make_pair(std::string("redrawn_individuals"), std::string("0")));
  ASSERT_EQ(c.shapes.size(), static_cast<size_t>(3 * m));
  // the individuals' slopes (fixed + random) average to the fixed slope; the random effects have
  // the configured sd; residuals about each individual's line are the N(0, 0.3) errors
  double slopeR = 0, sloper = 0, bsq = 0, res = 0, resSq = 0;
  for (const auto& s : c.shapes) {
    EXPECT_GE(s.time, 2.0);
    EXPECT_LT(s.time, 6.0);
    const double lineR = (2 + s.values[2]) * s.time + 30 + s.values[3];
    const double liner = (-1 + s.values[4]) * s.time + 15 + s.values[5];
    res += (s.values[0] - lineR) + (s.values[1] - liner);
    resSq += std::pow(s.values[0] - lineR, 2) + std::pow(s.values[1] - liner, 2);
    if (s.name.back() == '0') {  // once per individual
      slopeR += (2 + s.values[2]) / m;
      sloper += (-1 + s.values[4]) / m;
      bsq += (s.values[2] * s.values[2] + s.values[3] * s.values[3] + s.values[4] * s.values[4] + s.values[5] * s.values[5]) / (4.0 * m);
    }
  }
  const double nres = 2.0 * c.shapes.size();
  EXPECT_NEAR(slopeR, 2.0, 0.03);  // standard error 0.4 / sqrt(2000) = 0.009
  EXPECT_NEAR(sloper, -1.0, 0.03);
  EXPECT_NEAR(std::sqrt(bsq), 0.4, 0.01);
  EXPECT_NEAR(res / nres, 0.0, 0.01);  // standard error 0.3 / sqrt(12000) = 0.003
  EXPECT_NEAR(std::sqrt(resSq / nres), 0.3, 0.006);
  // pooled least-squares slope of R on t over all shapes recovers the fixed slope
  double mt = 0, mR = 0;
  for (const auto& s : c.shapes) {
    mt += s.time / c.shapes.size();
    mR += s.values[0] / c.shapes.size();
  }
  double stt = 0, stR = 0;
  for (const auto& s : c.shapes) {
    stt += (s.time - mt) * (s.time - mt);
    stR += (s.time - mt) * (s.values[0] - mR);
  }
  EXPECT_NEAR(stR / stt, 2.0, 0.1);
}

TEST(Cohort, DissertationLongitudinalDefaultsGiveValidTori) {
  // Chapter 4 defaults (X ~ U(2, 10), b ~ N(0, 0.4), e ~ N(0, 0.3)): r = 15 - t can reach 0 for
  // steep random slopes; such individuals are redrawn, and every written torus is valid.
  const Cohort c = drawCohort(optionsFor("longitudinal_torus", {{"count", "11"}}));
  ASSERT_EQ(c.shapes.size(), 33u);
  for (const auto& s : c.shapes) {
    EXPECT_GT(s.values[1], 0);
    EXPECT_LT(s.values[1], s.values[0]);
  }
}

TEST(Cohort, TwoGroupLongitudinalVariant) {
  const Cohort c = drawCohort(optionsFor("longitudinal_torus", {{"count", "22"}, {"groups", "2"},
                                                                {"time_values", "0 0.5 1"},
                                                                {"fixed_effects_major", "0 30 0 30"},
                                                                {"fixed_effects_minor", "0 15 3 15"},
                                                                {"random_effect_sd", "0.3"}, {"error_sd", "0.1"}}));
  ASSERT_EQ(c.shapes.size(), 66u);
  double change[2] = {0, 0};
  for (size_t k = 0; k < c.shapes.size(); k += 3) {
    EXPECT_EQ(c.shapes[k].time, 0.0);
    EXPECT_EQ(c.shapes[k + 2].time, 1.0);
    change[c.shapes[k].group] += (c.shapes[k + 2].values[1] - c.shapes[k].values[1]) / 11;
  }
  EXPECT_NEAR(change[0], 0.0, 0.5);
  EXPECT_NEAR(change[1], 3.0, 0.5);
}

TEST(Cohort, TimePointCountsMayDifferBetweenIndividuals) {
  const Cohort listed = drawCohort(optionsFor("longitudinal_torus", {{"count", "3"}, {"time_points", "1 2 4"}}));
  EXPECT_EQ(listed.shapes.size(), 7u);
  const Cohort ranged = drawCohort(optionsFor("longitudinal_torus", {{"count", "50"}, {"time_points_range", "2 5"}}));
  std::vector<int> counts(50, 0);
  for (const auto& s : ranged.shapes) counts[static_cast<size_t>(s.subject)]++;
  EXPECT_EQ(*std::min_element(counts.begin(), counts.end()), 2);
  EXPECT_EQ(*std::max_element(counts.begin(), counts.end()), 5);
}

TEST(Cohort, InvalidDrawsNameTheShape) {
  // r slope so steep that the minor radius crosses zero
  try {
    drawCohort(optionsFor("torus", {{"minor_radius_intercept", "1"}, {"minor_radius_slope", "-5"}}));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("shape torus_"), std::string::npos) << e.what();
  }
  // a grid too small for the shapes
  try {
    drawCohort(optionsFor("sphere", {{"size", "10"}}));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("but the image grid covers only"), std::string::npos) << e.what();
  }
}

TEST(Cohort, DissertationParameterFilesDrawTheirCohorts) {
  const std::string dir = std::string(PSSM_SOURCE_DIR) + "/Testing/Generate/data/dissertation/";
  const std::vector<std::pair<std::string, size_t>> files = {
      {"tori_p0.01.xml", 40}, {"tori_p0.1.xml", 40}, {"longitudinal_tori.xml", 33},
      {"longitudinal_tori_two_groups.xml", 66}, {"coffee_beans_one_slot.xml", 10},
      {"coffee_beans_two_slots.xml", 10}, {"box_bump_2d.xml", 24}, {"box_bump_3d.xml", 24}};
  for (const auto& f : files) {
    const Parameters p = parseParameterFile(dir + f.first, generateParameterTable());
    const Cohort c = drawCohort(generateOptions(p));
    EXPECT_EQ(c.shapes.size(), f.second) << f.first;
  }
}
