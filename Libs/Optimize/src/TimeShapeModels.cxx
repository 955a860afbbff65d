#include "pssm/Optimize/TimeShapeModels.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << v;
  return s.str();
}

/// Throws when t has a non-finite value or no spread (max - min <= 1e-12 max|t|).
void checkExplanatory(const Vector& t, const std::string& who) {
  for (Eigen::Index n = 0; n < t.size(); ++n)
    if (!std::isfinite(t[n]))
      throw InvalidArgument(who + ": explanatory value " + std::to_string(n) + " is not finite");
  const double lo = t.minCoeff(), hi = t.maxCoeff();
  if (hi - lo <= 1e-12 * t.cwiseAbs().maxCoeff())
    throw InvalidArgument(who + ": the explanatory variable is constant (all " + std::to_string(t.size()) +
                          " values are " + number(lo) + "); the slope is not identifiable");
}

void checkColumns(const Matrix& Y, Eigen::Index expected, const std::string& who) {
  if (Y.cols() != expected)
    throw InvalidArgument(who + ": " + std::to_string(expected) + " explanatory values but the shape matrix has " +
                          std::to_string(Y.cols()) + " shapes (columns)");
}

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;

}  // namespace

// ---------------------------------------------------------------- regression

RegressionShapeModel::RegressionShapeModel(Vector explanatory) : t_(std::move(explanatory)) {
  if (t_.size() < 2)
    throw InvalidArgument("regression model: needs at least 2 explanatory values, got " + std::to_string(t_.size()));
  checkExplanatory(t_, "regression model");
  meanT_ = t_.mean();
  centered_ = t_.array() - meanT_;
  sumSquares_ = centered_.squaredNorm();
}

void RegressionShapeModel::residuals(const Matrix& Y, Matrix& R) {
  checkColumns(Y, t_.size(), "regression model");
  const Eigen::Index N = Y.cols();
  // Column sweeps in a fixed order: ybar = mean of the columns, b = sum_n tc_n y_n / sum tc^2.
  Vector sum = Vector::Zero(Y.rows()), cross = Vector::Zero(Y.rows());
  for (Eigen::Index n = 0; n < N; ++n) {
    sum += Y.col(n);
    cross += centered_[n] * Y.col(n);
  }
  const Vector mean = sum / double(N);
  slope_ = cross / sumSquares_;
  intercept_ = mean - meanT_ * slope_;
  R.resize(Y.rows(), N);
  for (Eigen::Index n = 0; n < N; ++n) R.col(n) = Y.col(n) - mean - centered_[n] * slope_;
}

// ---------------------------------------------------------------- mixed effects

namespace {

/// The per-row computations at given sigma^2, D. W_i = (s2 I + Z_i D Z_i^T)^-1 is never formed:
/// with G_i = (s2 I + D S_i)^-1 D (2x2, S_i = Z_i^T Z_i), W_i = (I - Z_i G_i Z_i^T) / s2.
struct RowWork {
  RowWork(const std::vector<std::vector<int>>& subjectShapes, const std::vector<Mat2>& subjectS, const Vector& times,
          Eigen::Index shapeCount)
      : shapes(&subjectShapes), S(&subjectS), t(&times), values(static_cast<size_t>(shapeCount)) {}
  const std::vector<std::vector<int>>* shapes;  // per subject
  const std::vector<Mat2>* S;
  const Vector* t;
  std::vector<double> values;  ///< the current row of Y or of the gradient
  std::vector<Mat2> G, GS;
  std::vector<Vec2> zy, b;
  std::vector<double> yy;  ///< per subject: sum of y_n^2 (project)
  Mat2 XtWX;
  Vec2 alpha;

  size_t subjects() const { return shapes->size(); }

  /// G_i, G_i S_i and X^T W X at (s2, D); false when X^T W X is singular.
  bool prepare(double s2, const Mat2& D) {
    const size_t m = subjects();
    G.resize(m);
    GS.resize(m);
    XtWX.setZero();
    for (size_t i = 0; i < m; ++i) {
      const Mat2& Si = (*S)[i];
      Mat2 g = (s2 * Mat2::Identity() + D * Si).inverse() * D;
      G[i] = 0.5 * (g + g.transpose());
      GS[i] = G[i] * Si;
      XtWX += (Si - Si * GS[i]) / s2;  // Z^T W Z
    }
    XtWX = 0.5 * (XtWX + XtWX.transpose()).eval();
    return XtWX.determinant() > 0;
  }

  /// zy_i = Z_i^T y_i and yy_i = y_i^T y_i.
  void project(const double* y) {
    const size_t m = subjects();
    zy.resize(m);
    yy.resize(m);
    for (size_t i = 0; i < m; ++i) {
      Vec2 s = Vec2::Zero();
      double q = 0;
      for (int n : (*shapes)[i]) {
        s += y[n] * Vec2(1.0, (*t)[n]);
        q += y[n] * y[n];
      }
      zy[i] = s;
      yy[i] = q;
    }
  }

  /// e_i^T e_i with e_i = y_i - Z_i (alpha + b_i), from the sufficient statistics of project():
  /// y^T y - 2 beta^T Z^T y + beta^T S beta (O(1) per subject instead of O(n_i)).
  double residualSquares(size_t i) const {
    const Vec2 beta = alpha + b[i];
    return yy[i] - 2.0 * beta.dot(zy[i]) + beta.dot((*S)[i] * beta);
  }

  /// alpha = (X^T W X)^-1 X^T W y (GLS) and b_i = D Z_i^T W_i (y_i - X_i alpha) (empirical Bayes).
  void effects(double s2, const Mat2& D) {
    const size_t m = subjects();
    Vec2 XtWy = Vec2::Zero();
    for (size_t i = 0; i < m; ++i) XtWy += (zy[i] - GS[i].transpose() * zy[i]) / s2;
    alpha = XtWX.inverse() * XtWy;
    b.resize(m);
    for (size_t i = 0; i < m; ++i) {
      const Vec2 zr = zy[i] - (*S)[i] * alpha;                     // Z^T r
      b[i] = D * ((zr - GS[i].transpose() * zr) / s2);             // D Z^T W r
    }
  }

  double residual(const double* y, int n, size_t i) const {
    const Vec2 beta = alpha + b[i];
    return y[n] - (beta[0] + beta[1] * (*t)[n]);
  }
};

}  // namespace

MixedEffectsShapeModel::MixedEffectsShapeModel(Vector explanatory, std::vector<std::string> subjects,
                                               MixedEffectsOptions options)
    : t_(std::move(explanatory)), options_(options) {
  const std::string who = "mixed-effects model";
  if (Eigen::Index(subjects.size()) != t_.size())
    throw InvalidArgument(who + ": " + std::to_string(t_.size()) + " explanatory values but " +
                          std::to_string(subjects.size()) + " subject ids");
  if (options_.iterations < 1)
    throw InvalidArgument(who + ": EM iterations must be >= 1, got " + std::to_string(options_.iterations));
  if (!(options_.tolerance >= 0) || !std::isfinite(options_.tolerance))
    throw InvalidArgument(who + ": EM tolerance must be finite and >= 0, got " + number(options_.tolerance));
  if (t_.size() < 2)
    throw InvalidArgument(who + ": needs at least 2 shapes, got " + std::to_string(t_.size()));
  checkExplanatory(t_, who);
  std::map<std::string, int> index;
  subjectOfShape_.resize(subjects.size());
  for (size_t n = 0; n < subjects.size(); ++n) {
    if (subjects[n].empty()) throw InvalidArgument(who + ": shape " + std::to_string(n) + " has an empty subject id");
    auto it = index.find(subjects[n]);
    if (it == index.end()) {
      it = index.emplace(subjects[n], int(subjectIds_.size())).first;
      subjectIds_.push_back(subjects[n]);
      subjectShapes_.emplace_back();
    }
    subjectOfShape_[n] = it->second;
    subjectShapes_[size_t(it->second)].push_back(int(n));
  }
  if (subjectShapes_.size() < 2)
    throw InvalidArgument(who + ": all " + std::to_string(t_.size()) + " shapes belong to one subject ('" +
                          subjectIds_.front() + "'); random effects need at least 2 subjects (use the regression model)");
  bool within = false;
  for (const std::vector<int>& group : subjectShapes_) {
    Mat2 Si = Mat2::Zero();
    double lo = t_[group.front()], hi = lo;
    for (int n : group) {
      const Vec2 z(1.0, t_[n]);
      Si += z * z.transpose();
      lo = std::min(lo, t_[n]);
      hi = std::max(hi, t_[n]);
    }
    subjectS_.push_back(Si);
    within = within || hi > lo;
  }
  if (!within)
    throw InvalidArgument(who + ": no subject has shapes at two different values of the explanatory variable (" +
                          std::to_string(subjectShapes_.size()) + " subjects); the random slopes are not identifiable");
}

Eigen::Matrix2d MixedEffectsShapeModel::randomEffectsCovariance(Eigen::Index row) const {
  Mat2 D;
  D << covariance_(row, 0), covariance_(row, 1), covariance_(row, 1), covariance_(row, 2);
  return D;
}

void MixedEffectsShapeModel::residuals(const Matrix& Y, Matrix& R) {
  checkColumns(Y, t_.size(), "mixed-effects model");
  const Eigen::Index rows = Y.rows(), N = Y.cols();
  const size_t m = subjectShapes_.size();
  const std::vector<std::vector<int>>& shapes = subjectShapes_;
  const std::vector<Mat2>& S = subjectS_;
  // a warm start continues from the previous fit's variances (same rows)
  const bool warm = options_.warmIterations > 0 && sigma2_.size() == rows && covariance_.rows() == rows;
  const Vector previousSigma2 = warm ? sigma2_ : Vector();
  const Matrix previousCovariance = warm ? covariance_ : Matrix();
  fixedIntercept_.resize(rows);
  fixedSlope_.resize(rows);
  sigma2_.resize(rows);
  covariance_.resize(rows, 3);
  randomIntercepts_.resize(rows, Eigen::Index(m));
  randomSlopes_.resize(rows, Eigen::Index(m));
  iterationsRun_.assign(size_t(rows), 0);
  R.resize(rows, N);
  std::vector<char> failed(size_t(rows), 0);
  const double tol = options_.tolerance;

#pragma omp parallel
  {
    RowWork w(shapes, S, t_, N);
    std::vector<double>& y = w.values;
#pragma omp for schedule(static)
    for (Eigen::Index r = 0; r < rows; ++r) {
      // the row about its mean (added back to the intercept): the sums of squares below are
      // formed from sufficient statistics, which is accurate for centred values
      const double mean = Y.row(r).mean();
      for (Eigen::Index n = 0; n < N; ++n) y[size_t(n)] = Y(r, n) - mean;
      const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
      if (*lo == *hi) {  // a constant row: the model is exact, nothing to estimate
        fixedIntercept_[r] = Y(r, 0);
        fixedSlope_[r] = 0;
        sigma2_[r] = 0;
        covariance_.row(r).setZero();
        randomIntercepts_.row(r).setZero();
        randomSlopes_.row(r).setZero();
        R.row(r).setZero();
        continue;
      }
      w.project(y.data());
      double s2 = 1;
      Mat2 D = Mat2::Identity();
      int limit = options_.iterations;
      if (warm && previousSigma2[r] > 0 && std::isfinite(previousSigma2[r])) {
        s2 = previousSigma2[r];
        D << previousCovariance(r, 0), previousCovariance(r, 1), previousCovariance(r, 1), previousCovariance(r, 2);
        limit = options_.warmIterations;
      }
      bool ok = true;
      int it = 0;
      while (it < limit) {
        if (!w.prepare(s2, D)) {
          ok = false;
          break;
        }
        w.effects(s2, D);
        // E-step expectations (§3.2): sum e^T e + s2 tr(I - s2 W_i) and b b^T + D - D Z^T W Z D.
        double ssq = 0, trace = 0;
        Mat2 Dsum = Mat2::Zero();
        for (size_t i = 0; i < m; ++i) {
          ssq += std::max(w.residualSquares(i), 0.0);
          trace += w.GS[i].trace();
          const Mat2 ZWZ = (S[i] - S[i] * w.GS[i]) / s2;
          Dsum += w.b[i] * w.b[i].transpose() + D - D * ZWZ * D;
        }
        const double s2n = (ssq + s2 * trace) / double(N);
        Mat2 Dn = Dsum / double(m);
        Dn = 0.5 * (Dn + Dn.transpose()).eval();
        ++it;
        bool converged = false;
        if (tol > 0) {
          converged = std::abs(s2n - s2) <= tol * s2n;
          for (int k = 0; k < 2 && converged; ++k)
            for (int l = 0; l < 2 && converged; ++l)
              converged = std::abs(Dn(k, l) - D(k, l)) <= tol * std::sqrt(Dn(k, k) * Dn(l, l));
        }
        s2 = s2n;
        D = Dn;
        if (!(s2 > 0) || !std::isfinite(s2) || !D.allFinite()) {
          ok = false;
          break;
        }
        if (converged) break;
      }
      if (ok && w.prepare(s2, D)) {
        w.effects(s2, D);
        ok = w.alpha.allFinite();
      } else {
        ok = false;
      }
      iterationsRun_[size_t(r)] = it;
      if (!ok) {
        failed[size_t(r)] = 1;
        continue;
      }
      fixedIntercept_[r] = w.alpha[0] + mean;
      fixedSlope_[r] = w.alpha[1];
      sigma2_[r] = s2;
      covariance_(r, 0) = D(0, 0);
      covariance_(r, 1) = D(0, 1);
      covariance_(r, 2) = D(1, 1);
      for (size_t i = 0; i < m; ++i) {
        randomIntercepts_(r, Eigen::Index(i)) = w.b[i][0];
        randomSlopes_(r, Eigen::Index(i)) = w.b[i][1];
        for (int n : shapes[i]) R(r, n) = w.residual(y.data(), n, i);
      }
    }
  }
  for (Eigen::Index r = 0; r < rows; ++r)
    if (failed[size_t(r)])
      throw NumericalError("mixed-effects model: the EM estimates of row " + std::to_string(r) +
                           " became non-finite or singular after " + std::to_string(iterationsRun_[size_t(r)]) +
                           " iterations");
  double sum = 0;
  for (Eigen::Index n = 0; n < N; ++n) sum += R.col(n).squaredNorm();
  vEpsilon_ = sum / double(N);
}

std::vector<double> MixedEffectsShapeModel::state() const {
  std::vector<double> s;
  if (covariance_.rows() != sigma2_.size()) return s;
  s.reserve(std::size_t(4 * sigma2_.size()));
  for (Eigen::Index r = 0; r < sigma2_.size(); ++r) {
    s.push_back(sigma2_[r]);
    for (int k = 0; k < 3; ++k) s.push_back(covariance_(r, k));
  }
  return s;
}

void MixedEffectsShapeModel::setState(const std::vector<double>& s) {
  if (s.size() % 4 != 0)
    throw InvalidArgument("mixed-effects model: a state has 4 values per row, got " + std::to_string(s.size()));
  const Eigen::Index rows = Eigen::Index(s.size() / 4);
  sigma2_.resize(rows);
  covariance_.resize(rows, 3);
  for (Eigen::Index r = 0; r < rows; ++r) {
    sigma2_[r] = s[std::size_t(4 * r)];
    for (int k = 0; k < 3; ++k) covariance_(r, k) = s[std::size_t(4 * r + 1 + k)];
  }
}

void MixedEffectsShapeModel::residualsAtFixedVariance(const Matrix& Y, Matrix& R) const {
  checkColumns(Y, t_.size(), "mixed-effects model");
  if (sigma2_.size() != Y.rows())
    throw InvalidArgument("mixed-effects model: residualsAtFixedVariance needs a fit of " + std::to_string(Y.rows()) +
                          " rows first, have " + std::to_string(sigma2_.size()));
  const size_t m = subjectShapes_.size();
  const std::vector<std::vector<int>>& shapes = subjectShapes_;
  const std::vector<Mat2>& S = subjectS_;
  R.resize(Y.rows(), Y.cols());
  RowWork w(shapes, S, t_, Y.cols());
  std::vector<double>& y = w.values;
  for (Eigen::Index r = 0; r < Y.rows(); ++r) {
    for (Eigen::Index n = 0; n < Y.cols(); ++n) y[size_t(n)] = Y(r, n);
    if (sigma2_[r] == 0) {  // a constant row at fit time: the model is its mean
      R.row(r) = Y.row(r).array() - Y.row(r).mean();
      continue;
    }
    const Mat2 D = randomEffectsCovariance(r);
    if (!w.prepare(sigma2_[r], D)) throw NumericalError("mixed-effects model: singular X^T W X in row " + std::to_string(r));
    w.project(y.data());
    w.effects(sigma2_[r], D);
    for (size_t i = 0; i < m; ++i)
      for (int n : shapes[i]) R(r, n) = w.residual(y.data(), n, i);
  }
}

void MixedEffectsShapeModel::residualGradientToShape(Matrix& gradient) const {
  if (options_.gradient == MixedEffectsGradient::Lagged) return;
  if (gradient.rows() != sigma2_.size() || gradient.cols() != t_.size())
    throw InvalidArgument("mixed-effects model: gradient is " + std::to_string(gradient.rows()) + " x " +
                          std::to_string(gradient.cols()) + ", the last fit " + std::to_string(sigma2_.size()) +
                          " x " + std::to_string(t_.size()));
  const Eigen::Index rows = gradient.rows(), N = gradient.cols();
  const size_t m = subjectShapes_.size();
  const std::vector<std::vector<int>>& shapes = subjectShapes_;
  const std::vector<Mat2>& S = subjectS_;
  // g M with M = s2 P (symmetric): u = s2 W g = g - Z G Z^T g, c = (X^T W X)^-1 X^T W g,
  // result = u - s2 W X c = u - Z (c - G S c).
#pragma omp parallel
  {
    RowWork w(shapes, S, t_, N);
    std::vector<double>& g = w.values;
#pragma omp for schedule(static)
    for (Eigen::Index r = 0; r < rows; ++r) {
      if (sigma2_[r] == 0) {  // constant at fit time: R = y - mean(y) near it, so centre
        gradient.row(r).array() -= gradient.row(r).mean();
        continue;
      }
      const double s2 = sigma2_[r];
      w.prepare(s2, randomEffectsCovariance(r));  // succeeded at fit time with the same values
      for (Eigen::Index n = 0; n < N; ++n) g[size_t(n)] = gradient(r, n);
      w.project(g.data());  // w.zy = Z^T g
      Vec2 v = Vec2::Zero();
      std::vector<Vec2>& Gzg = w.b;
      Gzg.resize(m);
      for (size_t i = 0; i < m; ++i) {
        Gzg[i] = w.G[i] * w.zy[i];
        v += (w.zy[i] - S[i] * Gzg[i]) / s2;  // Z^T u / s2
      }
      const Vec2 c = w.XtWX.inverse() * v;
      for (size_t i = 0; i < m; ++i) {
        const Vec2 ct = c - w.GS[i] * c;
        for (int n : shapes[i]) {
          const Vec2 z(1.0, t_[n]);
          gradient(r, n) = g[size_t(n)] - z.dot(Gzg[i]) - z.dot(ct);
        }
      }
    }
  }
}

std::vector<std::string> subjectsFromTimepointsPerSubject(int shapes, int timepointsPerSubject) {
  if (timepointsPerSubject < 1)
    throw InvalidArgument("timepts_per_subject must be >= 1, got " + std::to_string(timepointsPerSubject));
  if (shapes < 1 || shapes % timepointsPerSubject != 0)
    throw InvalidArgument(std::to_string(shapes) + " shapes are not a whole number of subjects with timepts_per_subject " +
                          std::to_string(timepointsPerSubject) + " each");
  std::vector<std::string> ids(static_cast<size_t>(shapes));
  for (int n = 0; n < shapes; ++n) ids[size_t(n)] = std::to_string(n / timepointsPerSubject);
  return ids;
}

}  // namespace pssm
