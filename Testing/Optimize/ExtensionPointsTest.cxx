// The optimizer's extension points used from outside the library: a domain written in a test
// file (an analytic sphere with its geodesic distance) goes through the particle system's
// neighbour query and the public Schedule without XML or files; the registries answer by name.
#include <gtest/gtest.h>

#include <cmath>

#include "GeodesicSphereDomain.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Optimize/Coverage.h"
#include "pssm/Optimize/DomainRegistry.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Optimize/ShapeModelRegistry.h"

using namespace pssm;

TEST(ExtensionPoints, NeighbourQueryUsesTheDomainsDistance) {
  auto sphere = std::make_shared<test::GeodesicSphereDomain>(1.0);
  ParticleSystem<3> ps(1, 1);
  ps.setDomain(0, sphere);
  // particle 1 at 1.0 rad (geodesic 1.00, chord 0.959), particle 2 at 1.02 rad (geodesic 1.02,
  // chord 0.976): both within a Euclidean radius 1, only particle 1 within geodesic radius 1.0001
  PositionsD<3> P(3, 3);
  P.row(0) = PointD<3>(1, 0, 0).transpose();
  P.row(1) = PointD<3>(std::cos(1.0), std::sin(1.0), 0).transpose();
  P.row(2) = PointD<3>(std::cos(1.02), 0, std::sin(1.02)).transpose();
  ps.setAllLocalPositions({P});
  std::vector<Neighbor> nb;
  ps.neighbors(0, 0, 1.0001, nb);
  ASSERT_EQ(nb.size(), 1u);
  EXPECT_EQ(nb[0].index, 1);
  EXPECT_NEAR(nb[0].distance, 1.0, 1e-12);  // the geodesic distance, not the chord
  ps.neighbors(0, 0, 1.03, nb);
  ASSERT_EQ(nb.size(), 2u);
  EXPECT_NEAR(nb[1].distance, 1.02, 1e-12);
  EXPECT_GT(sphere->refineCalls, 0);
}

TEST(ExtensionPoints, ScheduleRunsOnAnInMemoryDomainWithoutFiles) {
  constexpr int kShapes = 3;
  std::vector<std::shared_ptr<test::GeodesicSphereDomain>> spheres;
  ParticleSystem<3> ps(kShapes, 1);
  for (int s = 0; s < kShapes; ++s) {
    spheres.push_back(std::make_shared<test::GeodesicSphereDomain>(5.0 + s, PointD<3>(s, -s, 0.5 * s)));
    ps.setDomain(s, spheres.back());
  }
  ScheduleOptions o;
  o.numberOfParticles = {24};  // not a power of two: rounds of 1, 2, 4, 8, 8 new particles
  o.iterationsPerSplit = 40;
  o.optimizationIterations = 60;
  o.relativeWeighting = 10;
  o.procrustesInterval = 5;
  Schedule<3> schedule(ps, o);
  ASSERT_EQ(schedule.phases().size(), 6u);  // init1..init5, optimize
  EXPECT_EQ(schedule.phases()[4].split, std::vector<int>{8});
  int iterations = 0, phasesEnded = 0;
  Schedule<3>::Callbacks cb;
  cb.iteration = [&](int, const IterationRecord& rec) {
    ++iterations;
    EXPECT_TRUE(std::isfinite(rec.totalEnergy));
    return true;
  };
  cb.phaseEnd = [&](int, const PhaseReport&) { ++phasesEnded; };
  const ScheduleResult res = schedule.run(cb);
  EXPECT_FALSE(res.interrupted);
  EXPECT_EQ(phasesEnded, 6);
  EXPECT_EQ(iterations, schedule.progress().totalIterations);
  EXPECT_LE(iterations, schedule.plannedIterations());
  for (int s = 0; s < kShapes; ++s) {
    ASSERT_EQ(ps.numParticles(0), 24);
    EXPECT_GT(spheres[std::size_t(s)]->refineCalls, 0) << "the optimizer's neighbour search used the domain";
    for (int i = 0; i < 24; ++i)
      EXPECT_NEAR((ps.localPosition(s, i) - PointD<3>(s, -s, 0.5 * s)).norm(), 5.0 + s, 1e-9);
  }
  // spread over each sphere: no surface point farther than 2 mean spacings from a particle
  EXPECT_LT(res.phases.back().coverage, 2.0);
}

TEST(ExtensionPoints, ScheduleChecksItsInputsUpFront) {
  ParticleSystem<3> ps(2, 1);
  ps.setDomain(0, std::make_shared<test::GeodesicSphereDomain>(5.0));
  ScheduleOptions o;
  o.numberOfParticles = {8};
  try {
    Schedule<3> s(ps, o);
    FAIL() << "no error for a missing domain";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "particle system: domain 1 has not been set");
  }
  ps.setDomain(1, std::make_shared<test::GeodesicSphereDomain>(6.0));
  o.endingRegularization = -1;
  EXPECT_THROW(Schedule<3>(ps, o), InvalidArgument);
}

// A registered shape model reaches the optimization phase by name and runs there.
TEST(ExtensionPoints, ScheduleUsesTheNamedShapeModel) {
  constexpr int kShapes = 4;
  ParticleSystem<3> ps(kShapes, 1);
  for (int s = 0; s < kShapes; ++s) ps.setDomain(s, std::make_shared<test::GeodesicSphereDomain>(5.0 + s));
  ScheduleOptions o;
  o.numberOfParticles = {16};
  o.iterationsPerSplit = 20;
  o.optimizationIterations = 30;
  o.shapeModel = "regression";
  o.shapeModelInput.explanatory = {0, 1, 2, 3};
  Schedule<3> schedule(ps, o);
  const auto* term = dynamic_cast<EnsembleEntropyTerm*>(schedule.phases().back().settings.correspondence.get());
  ASSERT_NE(term, nullptr);
  EXPECT_EQ(const_cast<EnsembleEntropyTerm*>(term)->model().name(), "regression");
  const ScheduleResult res = schedule.run();
  EXPECT_TRUE(std::isfinite(res.last.correspondenceEnergy));
  o.shapeModelInput.explanatory = {0, 1, 2};
  try {
    Schedule<3> bad(ps, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "<explanatory_variable> has 3 values for 4 shapes");
  }
}

TEST(ExtensionPoints, RegistriesAnswerByName) {
  ASSERT_NE(findDomainType("image"), nullptr);
  ASSERT_NE(findDomainType("mesh"), nullptr);
  EXPECT_EQ(findDomainType("contour"), nullptr);
  EXPECT_EQ(domainTypeNames(), "image, mesh");
  // An extension only one type reads decides; others (.vtk) take the declared type.
  EXPECT_EQ(domainTypeOf("image", "/a/b.PLY"), "mesh");
  EXPECT_EQ(domainTypeOf("mesh", "/a/b.nii.gz"), "image");
  EXPECT_EQ(domainTypeOf("mesh", "/a/b.vtk"), "mesh");
  EXPECT_EQ(domainTypeOf("image", "/a/b.vtk"), "image");
  EXPECT_EQ(shapeModelType("mean").make({}, 4)->name(), "mean");
  EXPECT_EQ(shapeModelNames(), "mean, regression, mixed_effects");
  try {
    shapeModelType("quadratic");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("<shape_model> 'quadratic' is not a shape model (known: mean"),
              std::string::npos);
  }
}

// A solver status reaches the iteration record: Procrustes capped at one iteration with a zero
// tolerance reports that it did not converge; with its defaults it converges.
TEST(ExtensionPoints, ProcrustesStatusIsReported) {
  ParticleSystem<3> ps(3, 1);
  for (int s = 0; s < 3; ++s) ps.setDomain(s, std::make_shared<test::GeodesicSphereDomain>(5.0 + s));
  ScheduleOptions o;
  o.numberOfParticles = {16};
  o.iterationsPerSplit = 10;
  o.optimizationIterations = 0;
  Schedule<3> schedule(ps, o);
  schedule.run();
  PhaseSettings phase;
  phase.iterations = 2;
  phase.procrustesInterval = 1;
  phase.procrustes.maxIterations = 1;
  phase.procrustes.tolerance = 0;
  Optimizer<3>& opt = schedule.optimizer();
  std::vector<IterationRecord> recs;
  opt.startPhase(phase);
  opt.run(phase, [&](const IterationRecord& r) {
    recs.push_back(r);
    return true;
  });
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_TRUE(recs[0].procrustesRan);
  EXPECT_FALSE(recs[0].procrustesConverged);
  phase.procrustes = PhaseSettings::defaultPhaseProcrustes();
  recs.clear();
  opt.startPhase(phase);
  opt.run(phase, [&](const IterationRecord& r) {
    recs.push_back(r);
    return true;
  });
  EXPECT_TRUE(recs[0].procrustesRan);
  EXPECT_TRUE(recs[0].procrustesConverged);
}

// A phase built by hand is checked before it runs: alpha <= 0 no longer waits for the first
// evaluation of the entropy.
TEST(ExtensionPoints, HandBuiltPhasesAreCheckedUpFront) {
  PhaseSettings p;
  p.name = "mine";
  p.correspondence = std::make_shared<EnsembleEntropyTerm>();
  EXPECT_NO_THROW(validatePhaseSettings(p));
  p.endRegularization = 0;
  try {
    validatePhaseSettings(p);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "phase 'mine': endRegularization must be finite and > 0");
  }
  p.endRegularization = 1;
  p.weight = -1;
  EXPECT_THROW(validatePhaseSettings(p), InvalidArgument);
  ParticleSystem<3> ps(1, 1);
  ps.setDomain(0, std::make_shared<test::GeodesicSphereDomain>(5.0));
  ps.initializeSingleParticle();
  Optimizer<3> opt(ps);
  EXPECT_THROW(opt.startPhase(p), InvalidArgument);
}
