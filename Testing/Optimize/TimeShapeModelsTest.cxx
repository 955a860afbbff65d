// Shape models of change over time (TimeShapeModels.h): the regression against closed-form
// least squares, the mixed-effects EM against statsmodels fixtures (Testing/data/mixed-effects,
// made once by make_fixtures.py there), the EM's likelihood never decreasing, input validation
// with exact messages, and finite-difference checks of the ensemble-entropy gradient with each
// model refitted inside the energy.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Threads.h"
#include "pssm/Optimize/ShapeSpaceTerms.h"
#include "pssm/Optimize/TimeShapeModels.h"
#include "ShapeSpaceTestSupport.h"

using namespace pssm;

namespace {

Vector uniformVector(int n, double lo, double hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  Vector v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

using pssm::test::centralDifference;
const auto uniformMatrix = pssm::test::randomMatrix;

template <class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no InvalidArgument)";
}

/// Largest relative error of the gradient against central differences of the energy, over
/// `samples` random entries (the energy evaluated by `term` with its model refitted each time).
double gradientError(ShapeSpaceTerm& term, const Matrix& Y, double alpha, int samples, unsigned seed,
                     const Matrix* gradient = nullptr) {
  ShapeSpaceEvaluation ev;
  term.evaluate(Y, alpha, ev);
  const Matrix G = gradient ? *gradient : ev.gradient;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> ri(0, int(Y.rows()) - 1), ci(0, int(Y.cols()) - 1);
  double worst = 0, scale = G.cwiseAbs().maxCoeff();
  for (int k = 0; k < samples; ++k) {
    const int i = ri(rng), j = ci(rng);
    const double fd = centralDifference(term, Y, alpha, i, j, 1e-5);
    worst = std::max(worst, std::abs(G(i, j) - fd) / scale);
  }
  term.evaluate(Y, alpha, ev);  // leave the model fitted at Y
  return worst;
}

// ------------------------------------------------------------------ fixtures

std::vector<std::vector<std::string>> readCsv(const std::string& name) {
  const std::string path = std::string(PSSM_SOURCE_DIR) + "/Testing/data/mixed-effects/" + name;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

double num(const std::string& s) { return std::stod(s); }

struct Fixture {
  Vector t;
  std::vector<std::string> subjects;
  Matrix Y;  // rows = coordinates
  struct Fit {
    double intercept, slope, sigma2, loglike;
    Eigen::Matrix2d D;
    std::map<std::string, Eigen::Vector2d> random;
  };
  std::vector<Fit> fits;
};

Fixture loadFixture(const std::string& name) {
  Fixture fx;
  const auto data = readCsv(name + "_data.csv");
  const int N = int(data.size()), rows = int(data.front().size()) - 2;
  fx.t.resize(N);
  fx.Y.resize(rows, N);
  for (int n = 0; n < N; ++n) {
    fx.subjects.push_back(data[n][0]);
    fx.t[n] = num(data[n][1]);
    for (int r = 0; r < rows; ++r) fx.Y(r, n) = num(data[n][2 + r]);
  }
  for (const auto& f : readCsv(name + "_fit.csv")) {
    Fixture::Fit fit;
    fit.intercept = num(f[1]);
    fit.slope = num(f[2]);
    fit.sigma2 = num(f[3]);
    fit.D << num(f[4]), num(f[5]), num(f[5]), num(f[6]);
    fit.loglike = num(f[7]);
    fx.fits.push_back(fit);
  }
  for (const auto& f : readCsv(name + "_random.csv"))
    fx.fits[size_t(std::stoi(f[0]))].random[f[1]] = Eigen::Vector2d(num(f[2]), num(f[3]));
  return fx;
}

/// Per subject (by id), its design X_i = [1, t] and values y_i, densely.
std::vector<std::pair<Matrix, Vector>> subjectBlocks(const Vector& y, const Vector& t,
                                                     const std::vector<std::string>& subjects) {
  std::map<std::string, std::vector<int>> groups;
  for (size_t n = 0; n < subjects.size(); ++n) groups[subjects[n]].push_back(int(n));
  std::vector<std::pair<Matrix, Vector>> blocks;
  for (const auto& [id, idx] : groups) {
    const int k = int(idx.size());
    Matrix X(k, 2);
    Vector yi(k);
    for (int a = 0; a < k; ++a) {
      X(a, 0) = 1;
      X(a, 1) = t[idx[a]];
      yi[a] = y[idx[a]];
    }
    blocks.emplace_back(X, yi);
  }
  return blocks;
}

/// The ML log-likelihood of one row, written out directly (dense V_i per subject).
double logLikelihood(const Vector& y, const Vector& t, const std::vector<std::string>& subjects,
                     const Eigen::Vector2d& alpha, double s2, const Eigen::Matrix2d& D) {
  double ll = 0;
  for (const auto& [X, yi] : subjectBlocks(y, t, subjects)) {
    const Eigen::Index k = X.rows();
    const Vector r = yi - X * alpha;
    const Matrix V = s2 * Matrix::Identity(k, k) + X * D * X.transpose();
    Eigen::LLT<Matrix> llt(V);
    const double logdet = 2 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    ll += -0.5 * (k * std::log(2 * M_PI) + logdet + r.dot(llt.solve(r)));
  }
  return ll;
}

/// The profile log-likelihood at (sigma^2, D): alpha at its GLS value, computed densely.
double profileLogLikelihood(const Vector& y, const Vector& t, const std::vector<std::string>& subjects, double s2,
                            const Eigen::Matrix2d& D) {
  Eigen::Matrix2d XtWX = Eigen::Matrix2d::Zero();
  Eigen::Vector2d XtWy = Eigen::Vector2d::Zero();
  for (const auto& [X, yi] : subjectBlocks(y, t, subjects)) {
    const Eigen::Index k = X.rows();
    const Matrix W = (s2 * Matrix::Identity(k, k) + X * D * X.transpose()).inverse();
    XtWX += X.transpose() * W * X;
    XtWy += X.transpose() * W * yi;
  }
  return logLikelihood(y, t, subjects, XtWX.inverse() * XtWy, s2, D);
}

/// Finite-difference loops run on one thread: they test values, not parallel speed, and stay
/// quick when ctest runs executables side by side.
struct SingleThread {
  SingleThread() { setThreadCount(1); }
  ~SingleThread() { setThreadCount(0); }
};

MixedEffectsOptions converged() {
  MixedEffectsOptions o;
  o.iterations = 200000;
  o.tolerance = 1e-13;
  return o;
}

/// A model whose residuals are the mixed-effects residuals at frozen sigma^2, D: the energy
/// whose exact gradient MixedEffectsGradient::FixedVariance claims to be.
class FixedVarianceView final : public ShapeModel {
public:
  explicit FixedVarianceView(std::shared_ptr<MixedEffectsShapeModel> m) : m_(std::move(m)) {}
  std::string name() const override { return "fixed_variance_view"; }
  void residuals(const Matrix& Y, Matrix& R) override { m_->residualsAtFixedVariance(Y, R); }
  void residualGradientToShape(Matrix& g) const override { m_->residualGradientToShape(g); }

private:
  std::shared_ptr<MixedEffectsShapeModel> m_;
};

/// Longitudinal coordinates: 8 subjects with 2-4 visits (in a scrambled order), rows with random
/// intercept and slope per subject plus noise.
struct Longitudinal {
  Vector t;
  std::vector<std::string> subjects;
  Matrix Y;
};

Longitudinal longitudinal(int rows, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);  // test data only; not part of any result
  const int visits[] = {3, 2, 4, 3, 2, 3, 4, 2};
  std::vector<std::pair<std::string, double>> shapes;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < visits[i]; ++k) shapes.emplace_back("subject" + std::to_string(i), 1 + 2 * k + u(rng));
  std::shuffle(shapes.begin(), shapes.end(), rng);
  Longitudinal L;
  const int N = int(shapes.size());
  L.t.resize(N);
  for (int n = 0; n < N; ++n) {
    L.subjects.push_back(shapes[n].first);
    L.t[n] = shapes[n].second;
  }
  L.Y.resize(rows, N);
  for (int r = 0; r < rows; ++r) {
    std::map<std::string, std::pair<double, double>> b;
    for (int i = 0; i < 8; ++i) b["subject" + std::to_string(i)] = {0.8 * g(rng), 0.3 * g(rng)};
    const double a0 = 2 * g(rng), a1 = g(rng);
    for (int n = 0; n < N; ++n) {
      const auto [b0, b1] = b[L.subjects[n]];
      L.Y(r, n) = a0 + b0 + (a1 + b1) * L.t[n] + 0.2 * g(rng);
    }
  }
  return L;
}

}  // namespace

// ================================================================== regression

TEST(RegressionShapeModel, RecoversTheLineOfNoiselessData) {
  const Vector t = uniformVector(9, -2, 5, 1);
  const Vector a = uniformVector(6, -10, 10, 2), b = uniformVector(6, -3, 3, 3);
  const Matrix Y = a.replicate(1, 9) + b * t.transpose();
  RegressionShapeModel model(t);
  Matrix R;
  model.residuals(Y, R);
  EXPECT_LT((model.intercept() - a).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((model.slope() - b).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(R.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(model.name(), "regression");
}

TEST(RegressionShapeModel, EqualsLeastSquaresByQrAndResidualsAreOrthogonalToTheDesign) {
  const int N = 13;
  const Vector t = uniformVector(N, 20, 40, 4);  // away from 0: intercept and slope correlate
  const Matrix Y = uniformMatrix(7, N, 5) * 3 + Vector::Ones(7) * t.transpose() * 0.5;
  RegressionShapeModel model(t);
  Matrix R;
  model.residuals(Y, R);
  Matrix X(N, 2);
  X.col(0).setOnes();
  X.col(1) = t;
  const auto qr = X.householderQr();
  for (int r = 0; r < 7; ++r) {
    const Eigen::Vector2d ab = qr.solve(Vector(Y.row(r).transpose()));
    EXPECT_NEAR(model.intercept()[r], ab[0], 1e-10 * std::max(1.0, std::abs(ab[0])));
    EXPECT_NEAR(model.slope()[r], ab[1], 1e-11);
    const Vector res = Y.row(r).transpose() - X * ab;
    EXPECT_LT((R.row(r).transpose() - res).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT(std::abs(R.row(r).sum()), 1e-11);              // R 1 = 0
    EXPECT_LT(std::abs(R.row(r).dot(t)), 1e-11 * t.norm());  // R t = 0
  }
}

TEST(RegressionShapeModel, RejectsBadInputsWithClearMessages) {
  EXPECT_EQ(messageOf([] { RegressionShapeModel(Vector::Constant(4, 2.5)); }),
            "regression model: the explanatory variable is constant (all 4 values are 2.5); the slope is not "
            "identifiable");
  EXPECT_EQ(messageOf([] { RegressionShapeModel(Vector::Constant(1, 1.0)); }),
            "regression model: needs at least 2 explanatory values, got 1");
  Vector t = uniformVector(5, 0, 1, 6);
  t[3] = std::nan("");
  EXPECT_EQ(messageOf([&] { RegressionShapeModel m(t); }), "regression model: explanatory value 3 is not finite");
  RegressionShapeModel model(uniformVector(5, 0, 1, 7));
  Matrix R;
  EXPECT_EQ(messageOf([&] { model.residuals(uniformMatrix(3, 6, 8), R); }),
            "regression model: 5 explanatory values but the shape matrix has 6 shapes (columns)");
}

TEST(RegressionShapeModel, EnsembleEntropyGradientIsExactWithTheModelRefittedInside) {
  SingleThread serial;
  // The energy E(Y) = entropy(Y - fit(Y)), refitted at every finite-difference point, against the
  // term's gradient with the identity map (the lag is exact: R = Y (I - H)).
  const Vector t = uniformVector(10, 0, 4, 9);
  for (int rows : {40, 6}) {  // dual (rows >= N) and primal paths
    auto model = std::make_shared<RegressionShapeModel>(t);
    EnsembleEntropyTerm term(model);
    const Matrix Y = uniformMatrix(rows, 10, 10) + Vector::Ones(rows) * t.transpose();
    const double error = gradientError(term, Y, 0.05, 40, 11);
    std::printf("[ measured ] regression refitted inside, %d rows: max |g - fd| / max |g| = %.1e\n", rows, error);
    EXPECT_LT(error, 1e-7) << rows;
    // and dE/dR (I - H) = dE/dR: the identity map drops nothing
    ShapeSpaceEvaluation ev;
    term.evaluate(Y, 0.05, ev);
    Matrix X(10, 2);
    X.col(0).setOnes();
    X.col(1) = t;
    const Matrix H = X * (X.transpose() * X).inverse() * X.transpose();
    const Matrix projected = ev.gradient * (Matrix::Identity(10, 10) - H);
    EXPECT_LT((projected - ev.gradient).cwiseAbs().maxCoeff(), 1e-12 * ev.gradient.cwiseAbs().maxCoeff());
  }
  auto model = std::make_shared<RegressionShapeModel>(t);
  MeanEnergyTerm mean(model);
  EXPECT_LT(gradientError(mean, uniformMatrix(12, 10, 12), 0, 30, 13), 1e-8);
}

// ================================================================== mixed effects

TEST(MixedEffectsShapeModel, MatchesStatsmodelsMaximumLikelihoodOnBalancedAndUnequalVisits) {
  double worstFixed = 0, worstSigma2 = 0, worstD = 0, worstRandom = 0, worstLoglike = 0;
  int most = 0;
  for (const char* name : {"balanced", "unequal"}) {
    const Fixture fx = loadFixture(name);
    ASSERT_EQ(fx.fits.size(), size_t(fx.Y.rows()));
    MixedEffectsShapeModel model(fx.t, fx.subjects, converged());
    Matrix R;
    model.residuals(fx.Y, R);
    for (Eigen::Index r = 0; r < fx.Y.rows(); ++r) {
      SCOPED_TRACE(std::string(name) + " row " + std::to_string(r));
      const Fixture::Fit& f = fx.fits[size_t(r)];
      EXPECT_LT(model.iterationsRun()[size_t(r)], converged().iterations);  // the tolerance stopped it
      const double s2 = model.residualVariance()[r];
      const Eigen::Matrix2d D = model.randomEffectsCovariance(r);
      // the package's two optimizers agree to <= 1.7e-7 relative on sigma^2 (README): tolerances above that
      worstFixed = std::max({worstFixed, std::abs(model.fixedIntercept()[r] - f.intercept) / std::sqrt(f.D(0, 0)),
                             std::abs(model.fixedSlope()[r] - f.slope) / std::sqrt(f.D(1, 1))});
      worstSigma2 = std::max(worstSigma2, std::abs(s2 - f.sigma2) / f.sigma2);
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l)
          worstD = std::max(worstD, std::abs(D(k, l) - f.D(k, l)) / std::sqrt(f.D(k, k) * f.D(l, l)));
      EXPECT_NEAR(model.fixedIntercept()[r], f.intercept, 1e-6 * std::sqrt(f.D(0, 0)) + 1e-9);
      EXPECT_NEAR(model.fixedSlope()[r], f.slope, 1e-6 * std::sqrt(f.D(1, 1)) + 1e-9);
      EXPECT_NEAR(s2, f.sigma2, 2e-6 * f.sigma2);
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) EXPECT_NEAR(D(k, l), f.D(k, l), 2e-6 * std::sqrt(f.D(k, k) * f.D(l, l)));
      ASSERT_EQ(model.subjects().size(), f.random.size());
      for (size_t i = 0; i < model.subjects().size(); ++i) {
        const Eigen::Vector2d b = f.random.at(model.subjects()[i]);
        worstRandom =
            std::max({worstRandom, std::abs(model.randomIntercepts()(r, Eigen::Index(i)) - b[0]) / std::sqrt(f.D(0, 0)),
                      std::abs(model.randomSlopes()(r, Eigen::Index(i)) - b[1]) / std::sqrt(f.D(1, 1))});
        EXPECT_NEAR(model.randomIntercepts()(r, Eigen::Index(i)), b[0], 2e-6 * std::sqrt(f.D(0, 0)));
        EXPECT_NEAR(model.randomSlopes()(r, Eigen::Index(i)), b[1], 2e-6 * std::sqrt(f.D(1, 1)));
      }
      // the EM reaches the package's maximum of the likelihood (or a hair above it)
      const Vector y = fx.Y.row(r).transpose();
      const double ll =
          logLikelihood(y, fx.t, fx.subjects, {model.fixedIntercept()[r], model.fixedSlope()[r]}, s2, D);
      worstLoglike = std::max(worstLoglike, std::abs(ll - f.loglike));
      EXPECT_GT(ll, f.loglike - 1e-9);
      EXPECT_LT(ll, f.loglike + 1e-6);
      // residual = y - fixed - random
      for (Eigen::Index n = 0; n < fx.Y.cols(); ++n) {
        const int i = model.subjectOfShape()[size_t(n)];
        const double fit = model.fixedIntercept()[r] + model.randomIntercepts()(r, i) +
                           (model.fixedSlope()[r] + model.randomSlopes()(r, i)) * fx.t[n];
        EXPECT_NEAR(R(r, n), y[n] - fit, 1e-12 * std::abs(y[n]) + 1e-12);
      }
    }
    EXPECT_NEAR(model.vEpsilon(), R.colwise().squaredNorm().mean(), 1e-14 * model.vEpsilon());
    for (int it : model.iterationsRun()) most = std::max(most, it);
  }
  std::printf("[ measured ] against statsmodels: fixed effects %.1e sd, sigma^2 %.1e rel, D %.1e (rel. to "
              "sqrt(D_kk D_ll)), random effects %.1e sd, log-likelihood %.1e abs; EM iterations <= %d\n",
              worstFixed, worstSigma2, worstD, worstRandom, worstLoglike, most);
}

TEST(MixedEffectsShapeModel, EmNeverDecreasesTheLikelihoodAndRunsTheFixedCountByDefault) {
  SingleThread serial;
  const Fixture fx = loadFixture("unequal");
  const Vector y = fx.Y.row(2).transpose();
  double previous = profileLogLikelihood(y, fx.t, fx.subjects, 1.0, Eigen::Matrix2d::Identity());
  for (int k = 1; k <= 40; ++k) {
    MixedEffectsOptions o;
    o.iterations = k;
    MixedEffectsShapeModel model(fx.t, fx.subjects, o);
    Matrix R;
    model.residuals(fx.Y.row(2), R);
    EXPECT_EQ(model.iterationsRun()[0], k);
    const double ll =
        profileLogLikelihood(y, fx.t, fx.subjects, model.residualVariance()[0], model.randomEffectsCovariance(0));
    EXPECT_GE(ll, previous - 1e-10) << k;
    previous = ll;
  }
  MixedEffectsShapeModel reference(fx.t, fx.subjects);
  EXPECT_EQ(reference.options().iterations, 50);
  Matrix R;
  reference.residuals(fx.Y, R);
  for (int it : reference.iterationsRun()) EXPECT_EQ(it, 50);
  // how far the reference's 50 iterations are from the maximum (documented, not a bound)
  double gap = 0;
  for (Eigen::Index r = 0; r < fx.Y.rows(); ++r)
    gap = std::max(gap, std::abs(reference.residualVariance()[r] - fx.fits[size_t(r)].sigma2) / fx.fits[size_t(r)].sigma2);
  std::printf("[ measured ] 50 EM iterations: sigma^2 within %.1e (relative) of the ML estimate\n", gap);
}

TEST(MixedEffectsShapeModel, ShapeOrderAndTimepointHelperDoNotChangeTheFit) {
  const Fixture fx = loadFixture("balanced");  // individual-major, 3 visits each
  const auto ids = subjectsFromTimepointsPerSubject(int(fx.t.size()), 3);
  EXPECT_EQ(ids[0], "0");
  EXPECT_EQ(ids[5], "1");
  EXPECT_EQ(ids.back(), "10");
  MixedEffectsShapeModel byHelper(fx.t, ids), byName(fx.t, fx.subjects);
  Matrix R1, R2;
  byHelper.residuals(fx.Y, R1);
  byName.residuals(fx.Y, R2);
  EXPECT_EQ(R1, R2);  // the same grouping: bitwise the same
  // reversed shape order: the same estimates, the residual columns reversed
  Matrix Yrev = fx.Y.rowwise().reverse();
  Vector trev = fx.t.reverse();
  std::vector<std::string> srev(fx.subjects.rbegin(), fx.subjects.rend());
  MixedEffectsShapeModel reversed(trev, srev);
  Matrix R3;
  reversed.residuals(Yrev, R3);
  EXPECT_LT((R3.rowwise().reverse() - R2).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((reversed.residualVariance() - byName.residualVariance()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(reversed.subjects().front(), fx.subjects.back());
}

TEST(MixedEffectsShapeModel, SameBitsForAnyThreadCount) {
  const Longitudinal L = longitudinal(64, 21);
  Matrix R1, R2, G1, G2;
  setThreadCount(1);
  MixedEffectsShapeModel a(L.t, L.subjects);
  a.residuals(L.Y, R1);
  G1 = uniformMatrix(64, int(L.t.size()), 22);
  a.residualGradientToShape(G1);
  setThreadCount(2);
  MixedEffectsShapeModel b(L.t, L.subjects);
  b.residuals(L.Y, R2);
  G2 = uniformMatrix(64, int(L.t.size()), 22);
  b.residualGradientToShape(G2);
  setThreadCount(0);
  EXPECT_EQ(R1, R2);
  EXPECT_EQ(G1, G2);
  EXPECT_EQ(a.residualVariance(), b.residualVariance());
}

TEST(MixedEffectsShapeModel, FixedVarianceGradientIsExactAndCloserToTheFullyRefittedEnergyThanTheLag) {
  SingleThread serial;
  const Longitudinal L = longitudinal(10, 31);
  const double alpha = 0.01;
  // (1) exact: the energy of the residuals at frozen sigma^2, D
  auto model = std::make_shared<MixedEffectsShapeModel>(L.t, L.subjects);
  EnsembleEntropyTerm full(model);
  ShapeSpaceEvaluation ev;
  full.evaluate(L.Y, alpha, ev);  // fits sigma^2, D at Y
  EnsembleEntropyTerm frozen(std::make_shared<FixedVarianceView>(model));
  const double exactError = gradientError(frozen, L.Y, alpha, 40, 32);
  EXPECT_LT(exactError, 1e-7);
  // (2) the energy with everything refitted (50 EM iterations inside), differenced at every
  // entry: both gradients descend it, the fixed-variance one along a closer direction
  MixedEffectsOptions lag;
  lag.gradient = MixedEffectsGradient::Lagged;
  EnsembleEntropyTerm laggedTerm(std::make_shared<MixedEffectsShapeModel>(L.t, L.subjects, lag));
  ShapeSpaceEvaluation el;
  laggedTerm.evaluate(L.Y, alpha, el);
  Matrix fd(L.Y.rows(), L.Y.cols());
  for (Eigen::Index i = 0; i < L.Y.rows(); ++i)
    for (Eigen::Index j = 0; j < L.Y.cols(); ++j) fd(i, j) = centralDifference(full, L.Y, alpha, i, j, 1e-5);
  const auto cosine = [&](const Matrix& g) { return (g.array() * fd.array()).sum() / (g.norm() * fd.norm()); };
  const double cFixed = cosine(ev.gradient), cLagged = cosine(el.gradient);
  std::printf("[ measured ] frozen-variance energy: max |g - fd| / max |g| = %.2e; fully refitted energy: "
              "cos(g, fd) fixed-variance %.3f (|g|/|fd| %.3f), lagged %.3f (|g|/|fd| %.3f)\n",
              exactError, cFixed, ev.gradient.norm() / fd.norm(), cLagged, el.gradient.norm() / fd.norm());
  EXPECT_GT(cLagged, 0.0);
  EXPECT_GT(cFixed, cLagged + 0.1);
}

TEST(MixedEffectsShapeModel, ConstantRowIsExact) {
  const Longitudinal L = longitudinal(3, 41);
  Matrix Y = L.Y;
  Y.row(1).setConstant(4.25);
  MixedEffectsShapeModel model(L.t, L.subjects);
  Matrix R;
  model.residuals(Y, R);
  EXPECT_EQ(model.fixedIntercept()[1], 4.25);
  EXPECT_EQ(model.fixedSlope()[1], 0.0);
  EXPECT_EQ(model.residualVariance()[1], 0.0);
  EXPECT_TRUE(R.row(1).isZero(0));
  EXPECT_GT(model.residualVariance()[0], 0.0);
}

TEST(MixedEffectsShapeModel, RejectsBadInputsWithClearMessages) {
  const Vector t = uniformVector(6, 0, 1, 51);
  const std::vector<std::string> two = {"a", "a", "a", "b", "b", "b"};
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(t, {"a", "b"}); }),
            "mixed-effects model: 6 explanatory values but 2 subject ids");
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(t, std::vector<std::string>(6, "p7")); }),
            "mixed-effects model: all 6 shapes belong to one subject ('p7'); random effects need at least 2 subjects "
            "(use the regression model)");
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(t, {"a", "b", "c", "d", "e", "f"}); }),
            "mixed-effects model: no subject has shapes at two different values of the explanatory variable (6 "
            "subjects); the random slopes are not identifiable");
  Vector tRepeat(6);
  tRepeat << 1, 1, 1, 2, 2, 2;  // each subject seen at one time only
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(tRepeat, two); }),
            "mixed-effects model: no subject has shapes at two different values of the explanatory variable (2 "
            "subjects); the random slopes are not identifiable");
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(Vector::Constant(6, 3.0), two); }),
            "mixed-effects model: the explanatory variable is constant (all 6 values are 3); the slope is not "
            "identifiable");
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(t, {"a", "a", "", "b", "b", "b"}); }),
            "mixed-effects model: shape 2 has an empty subject id");
  MixedEffectsOptions bad;
  bad.iterations = 0;
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(t, two, bad); }),
            "mixed-effects model: EM iterations must be >= 1, got 0");
  bad.iterations = 5;
  bad.tolerance = -1;
  EXPECT_EQ(messageOf([&] { MixedEffectsShapeModel m(t, two, bad); }),
            "mixed-effects model: EM tolerance must be finite and >= 0, got -1");
  MixedEffectsShapeModel model(t, two);
  Matrix R;
  EXPECT_EQ(messageOf([&] { model.residuals(uniformMatrix(2, 5, 52), R); }),
            "mixed-effects model: 6 explanatory values but the shape matrix has 5 shapes (columns)");
  EXPECT_EQ(messageOf([] { subjectsFromTimepointsPerSubject(10, 3); }),
            "10 shapes are not a whole number of subjects with timepts_per_subject 3 each");
  EXPECT_EQ(messageOf([] { subjectsFromTimepointsPerSubject(9, 0); }), "timepts_per_subject must be >= 1, got 0");
  // a subject seen once (a missed visit pattern taken to the extreme) is fine
  MixedEffectsShapeModel missed(t, {"a", "a", "a", "b", "b", "c"});
  missed.residuals(uniformMatrix(2, 6, 53), R);
  EXPECT_EQ(missed.subjects().size(), 3u);
  EXPECT_TRUE(R.allFinite());
}

// The warm start (mixed_effects_warm_iterations): refits continue the EM from the previous
// sigma^2 and D, so on fixed data 50 cold + 20 x 5 warm iterations end nearer the ML estimate than
// the reference's 50 cold ones; and a model given another's state() refits exactly as that one.
TEST(MixedEffectsShapeModel, WarmStartContinuesTheEmTowardsTheMaximumAndItsStateRoundTrips) {
  SingleThread serial;
  const Fixture fx = loadFixture("unequal");
  auto gapOf = [&](const MixedEffectsShapeModel& m) {
    double gap = 0;
    for (Eigen::Index r = 0; r < fx.Y.rows(); ++r)
      gap = std::max(gap, std::abs(m.residualVariance()[r] - fx.fits[size_t(r)].sigma2) / fx.fits[size_t(r)].sigma2);
    return gap;
  };
  MixedEffectsShapeModel cold(fx.t, fx.subjects);
  Matrix R;
  cold.residuals(fx.Y, R);
  MixedEffectsOptions o;
  o.warmIterations = 5;
  MixedEffectsShapeModel warm(fx.t, fx.subjects, o);
  EXPECT_TRUE(warm.state().empty());
  warm.residuals(fx.Y, R);
  for (int it : warm.iterationsRun()) EXPECT_EQ(it, 50);  // the first fit is the reference's
  EXPECT_EQ(gapOf(warm), gapOf(cold));
  for (int k = 0; k < 20; ++k) warm.residuals(fx.Y, R);
  for (int it : warm.iterationsRun()) EXPECT_LE(it, 5);
  std::printf("[ measured ] sigma^2 gap to ML: 50 cold %.2e, 50 cold + 20 x 5 warm %.2e\n", gapOf(cold), gapOf(warm));
  EXPECT_LT(gapOf(warm), 0.5 * gapOf(cold));
  // the state carries the fit: a fresh model given it refits bit for bit as the original
  MixedEffectsShapeModel copy(fx.t, fx.subjects, o);
  copy.setState(warm.state());
  ASSERT_EQ(copy.state().size(), std::size_t(4 * fx.Y.rows()));
  Matrix R1, R2;
  warm.residuals(fx.Y, R1);
  copy.residuals(fx.Y, R2);
  EXPECT_EQ(R1, R2);
  EXPECT_EQ(warm.residualVariance(), copy.residualVariance());
  EXPECT_THROW(copy.setState({1.0, 2.0, 3.0}), InvalidArgument);
}
