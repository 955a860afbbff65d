#pragma once
// Shape models of change over time for the correspondence terms (ShapeSpaceTerms.h): the shape
// regression of dissertation Chapter 3 (eq. 4-5) and the linear mixed-effects model of Chapter 4
// (eq. 6, EM of §3.2). Each is refitted on every residuals() call, row by row of the shape matrix
// Y (rows = features, one column per shape), and keeps the fitted parameters for the outputs.
// The equations, the EM steps, the gradient choice and the validation against a mixed-model
// package are in docs/algorithms/time-models.md.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pssm/Common/Types.h"
#include "pssm/Optimize/ShapeSpaceTerms.h"

namespace pssm {

/// Least-squares line per row: y ~ a + b t, refitted on every call (the reference's regression
/// interval 1); R = Y - (a 1^T + b t^T). The residual map is R = Y (I - H), H the hat matrix of
/// [1, t], a symmetric projection, so the default gradient map (identity) is exact.
class RegressionShapeModel final : public ShapeModel {
public:
  /// One explanatory value per shape (column). InvalidArgument when fewer than 2 values, a value
  /// is not finite, or t is constant (the slope is then not identifiable).
  explicit RegressionShapeModel(Vector explanatory);
  std::string name() const override { return "regression"; }
  /// InvalidArgument when Y's column count differs from the number of explanatory values.
  void residuals(const Matrix& Y, Matrix& R) override;

  const Vector& explanatory() const { return t_; }
  /// a (rows): the fitted shape at t = 0, from the last residuals() call (empty before).
  const Vector& intercept() const { return intercept_; }
  /// b (rows): the fitted change per unit t, from the last residuals() call (empty before).
  const Vector& slope() const { return slope_; }

private:
  Vector t_, centered_;
  double meanT_ = 0, sumSquares_ = 0;
  Vector intercept_, slope_;
};

/// How the mixed-effects model maps dE/dR to dE/dY.
enum class MixedEffectsGradient {
  /// dE/dY = dE/dR M, M = sigma^2 P, P = W - W X (X^T W X)^-1 X^T W (per row): the exact
  /// derivative of the residual when the fixed and random effects are refitted and sigma^2, D
  /// stay at their current estimates.
  FixedVariance,
  /// dE/dY = dE/dR (the whole model lags, as the reference does).
  Lagged,
};

struct MixedEffectsOptions {
  /// EM iterations per row (the reference runs a fixed 50); with tolerance > 0, the most.
  int iterations = 50;
  /// 0: always run `iterations`. > 0: stop a row once |d sigma^2| <= tol sigma^2 and every
  /// |dD_kl| <= tol sqrt(D_kk D_ll) in one iteration.
  double tolerance = 0;
  /// > 0: every refit after the first runs at most this many EM iterations, starting from the
  /// previous fit's sigma^2 and D of the row (the first fit, and rows whose previous fit was
  /// degenerate, start from sigma^2 = 1, D = I and run `iterations`). Refitted every optimization
  /// iteration, the EM then continues across iterations towards the ML estimate at a fraction of
  /// the cost. 0: every refit starts from sigma^2 = 1, D = I (the reference). The state is
  /// state()/setState().
  int warmIterations = 0;
  MixedEffectsGradient gradient = MixedEffectsGradient::FixedVariance;
};

/// Linear mixed-effects model per row (Laird-Ware, Z = X = [1, t]):
///   y_i = X_i (alpha + b_i) + e_i,  b_i ~ N(0, D) (2x2),  e_i ~ N(0, sigma^2 I),
/// with alpha (intercept, slope) the fixed effects and b_i the random effects of subject i.
/// sigma^2 and D are estimated by the ML EM of dissertation Ch. 4 §3.2 from sigma^2 = 1, D = I,
/// then alpha is the GLS estimate and b_i the empirical-Bayes estimate at the final sigma^2, D;
/// R = Y - X alpha - Z b. Rows are fitted independently (in parallel; the result does not depend
/// on the thread count). A row whose values are all equal gets alpha = (value, 0), b = 0,
/// sigma^2 = 0, D = 0, R = 0, and its gradient passes through unchanged.
class MixedEffectsShapeModel final : public ShapeModel {
public:
  /// explanatory: t per shape; subjects: a subject id per shape, any order, any number of shapes
  /// per subject (>= 1). InvalidArgument for: different counts, an empty id, a non-finite t,
  /// constant t, fewer than 2 subjects, no subject with two distinct t, bad options.
  MixedEffectsShapeModel(Vector explanatory, std::vector<std::string> subjects,
                         MixedEffectsOptions options = {});
  std::string name() const override { return "mixed_effects"; }
  /// Refit (EM per row) and write R. InvalidArgument when Y's column count differs from the
  /// number of shapes; NumericalError when an estimate becomes non-finite or sigma^2 reaches 0.
  void residuals(const Matrix& Y, Matrix& R) override;
  /// Per options.gradient; uses the estimates of the last residuals() call.
  void residualGradientToShape(Matrix& gradient) const override;
  /// The residuals of Y with the fixed and random effects refitted (GLS and empirical Bayes) at
  /// the sigma^2 and D of the last residuals() call, which is left unchanged: the map whose
  /// derivative MixedEffectsGradient::FixedVariance is.
  void residualsAtFixedVariance(const Matrix& Y, Matrix& R) const;

  const Vector& explanatory() const { return t_; }
  const MixedEffectsOptions& options() const { return options_; }
  /// The distinct subject ids in order of first appearance; random effects use this order.
  const std::vector<std::string>& subjects() const { return subjectIds_; }
  /// Per shape, its index into subjects().
  const std::vector<int>& subjectOfShape() const { return subjectOfShape_; }

  // Estimates of the last residuals() call (empty before); one entry or row per row of Y.
  const Vector& fixedIntercept() const { return fixedIntercept_; }
  const Vector& fixedSlope() const { return fixedSlope_; }
  /// rows x subjects().size()
  const Matrix& randomIntercepts() const { return randomIntercepts_; }
  const Matrix& randomSlopes() const { return randomSlopes_; }
  /// sigma^2 per row.
  const Vector& residualVariance() const { return sigma2_; }
  /// rows x 3: D(intercept, intercept), D(intercept, slope), D(slope, slope).
  const Matrix& randomEffectsCovariance() const { return covariance_; }
  Eigen::Matrix2d randomEffectsCovariance(Eigen::Index row) const;
  /// EM iterations run per row (options.iterations unless the tolerance stopped it earlier).
  const std::vector<int>& iterationsRun() const { return iterationsRun_; }
  /// Per row sigma^2 and D of the last fit (4 values a row); empty before the first fit.
  std::vector<double> state() const override;
  /// InvalidArgument for a size that is not a multiple of 4.
  void setState(const std::vector<double>& state) override;
  /// V_epsilon of Ch. 4 §3.3: the mean over shapes of the squared norm of the shape's residual.
  double vEpsilon() const { return vEpsilon_; }

private:
  Vector t_;
  std::vector<std::string> subjectIds_;
  std::vector<int> subjectOfShape_;
  std::vector<std::vector<int>> subjectShapes_;  ///< per subject, its column indices
  std::vector<Eigen::Matrix2d> subjectS_;        ///< per subject, Z^T Z with Z rows (1, t)
  MixedEffectsOptions options_;

  Vector fixedIntercept_, fixedSlope_, sigma2_;
  Matrix randomIntercepts_, randomSlopes_, covariance_;
  std::vector<int> iterationsRun_;
  double vEpsilon_ = 0;
};

/// Subject ids for the reference's `timepts_per_subject`: the shapes are individual-major, k per
/// individual, so shape n belongs to subject "n / k" (ids "0", "1", ...). InvalidArgument when
/// k < 1 or the shape count is not a multiple of k.
std::vector<std::string> subjectsFromTimepointsPerSubject(int shapes, int timepointsPerSubject);

}  // namespace pssm
