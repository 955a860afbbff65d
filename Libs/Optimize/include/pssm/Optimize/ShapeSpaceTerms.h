#pragma once
// Correspondence terms on the shape matrix Y (rows = features, one column per shape), plain
// Eigen (dissertation §2.1.3; reference notes §4.4, §4.5). A term is evaluated once per
// iteration, serially, before the per-shape sweeps; it yields the energy, dE/dY and, per shape,
// the curvature h_n of the quadratic model E(Y + dY_n) ~ E + <dE/dY_n, dY_n> + h_n |dY_n|^2 / 2
// that the step control uses for trial positions. See docs/algorithms/entropy-terms.md.
//
// The "shape model" hook: a term sees the residuals R = Y - model(Y) of a model refitted on
// every evaluation (the mean by default; regression or mixed-effects models plug in here). The
// term computes dE/dR and the model maps it to dE/dY (ShapeModel::residualGradientToShape). The
// default map is the identity ("the model lags"), which is exact whenever R = Y P with P a
// symmetric projection (the mean, the regression on t): see docs/algorithms/time-models.md.
#include <memory>
#include <string>

#include "pssm/Common/Types.h"

namespace pssm {

/// A model of the shapes whose residuals the correspondence term measures.
class ShapeModel {
public:
  virtual ~ShapeModel() = default;
  virtual std::string name() const = 0;
  /// Refit to Y (rows x N) and write the residuals R = Y - model(Y) (rows x N).
  virtual void residuals(const Matrix& Y, Matrix& R) = 0;
  /// Turn dE/dR (rows x N, at the residuals of the last residuals() call) into the dE/dY the
  /// optimizer uses, in place. Identity by default: exact when R = Y P with P a symmetric
  /// projection (P^2 = P = P^T) and dE/dR = R S with S commuting with P (both terms here, since
  /// S is a function of R^T R = P Y^T Y P), because then dE/dR P = R S P = R P S = R S.
  virtual void residualGradientToShape(Matrix& gradient) const { (void)gradient; }
  /// What a refit starts from besides Y (empty for stateless models): checkpointed so that a
  /// resumed run continues exactly (Schedule::shapeModelState).
  virtual std::vector<double> state() const { return {}; }
  virtual void setState(const std::vector<double>& state) { (void)state; }
};

/// model(Y) = the row mean of Y.
class MeanShapeModel final : public ShapeModel {
public:
  std::string name() const override { return "mean"; }
  void residuals(const Matrix& Y, Matrix& R) override;
};

struct ShapeSpaceEvaluation {
  double energy = 0;
  Matrix gradient;        ///< dE/dY, same size as Y
  Vector curvature;       ///< h_n >= 0 per shape (column)
};

/// A correspondence (shape-space) term.
class ShapeSpaceTerm {
public:
  virtual ~ShapeSpaceTerm() = default;
  virtual std::string name() const = 0;
  /// alpha: the current regularization (terms without one ignore it).
  virtual void evaluate(const Matrix& Y, double alpha, ShapeSpaceEvaluation& out) = 0;
  /// Whether the term uses alpha (its schedule is logged and checkpointed only then).
  virtual bool usesRegularization() const = 0;
  /// The shape model whose residuals the term measures (nullptr when none).
  virtual ShapeModel* shapeModel() { return nullptr; }
};

/// Ensemble entropy with regularization alpha, scaled as the reference's update (Y (Y^T Y/(N-1) +
/// alpha I)^-1): with K = R^T R/(N-1) (N x N) or, when the row count is smaller than N,
/// R R^T/(N-1) (the same nonzero spectrum),
///   E = (N-1)/2 * sum_{i=1..N} log(lambda_i + alpha),   dE/dR = R (K + alpha I)^-1,
/// lambda_i the N eigenvalues of the dual K (zero-padded from the primal when that is used).
/// Symmetric eigensolver; products in fixed-size column blocks (deterministic for any thread
/// count, parallel when OpenMP threads are available).
class EnsembleEntropyTerm final : public ShapeSpaceTerm {
public:
  explicit EnsembleEntropyTerm(std::shared_ptr<ShapeModel> model = std::make_shared<MeanShapeModel>());
  std::string name() const override { return "ensemble_entropy"; }
  void evaluate(const Matrix& Y, double alpha, ShapeSpaceEvaluation& out) override;
  bool usesRegularization() const override { return true; }
  ShapeModel& model() { return *model_; }
  ShapeModel* shapeModel() override { return model_.get(); }

private:
  std::shared_ptr<ShapeModel> model_;
  Matrix residual_;
};

/// The mean energy of initialization: E = |R|_F^2 / 2, dE/dR = R, h = 1 (pulls every shape
/// toward the model).
class MeanEnergyTerm final : public ShapeSpaceTerm {
public:
  explicit MeanEnergyTerm(std::shared_ptr<ShapeModel> model = std::make_shared<MeanShapeModel>());
  std::string name() const override { return "mean_energy"; }
  void evaluate(const Matrix& Y, double alpha, ShapeSpaceEvaluation& out) override;
  bool usesRegularization() const override { return false; }
  ShapeModel* shapeModel() override { return model_.get(); }

private:
  std::shared_ptr<ShapeModel> model_;
  Matrix residual_;
};

/// A sum of terms, each on its own rows of every particle's block: with rowsPerParticle rows per
/// particle (features stacked as in FeatureShapeMatrix), block k takes rows [offset_k, offset_k +
/// rows_k) of every particle, its term sees that sub-matrix Y_k, and
///   E = sum_k w_k E_k(Y_k),  dE/dY = the w_k dE_k/dY_k scattered back,  h_n = sum_k w_k h_{k,n}
/// (a curvature that bounds every block's). Dissertation Ch. 5 eq. 5: H(Z) + H(V), the position
/// entropy and the surface-normal entropy as two entropies, not one of the stacked features.
class BlockSumTerm final : public ShapeSpaceTerm {
public:
  struct Block {
    int offset = 0, rows = 0;
    std::shared_ptr<ShapeSpaceTerm> term;
    double weight = 1.0;
  };
  /// InvalidArgument when a block has no term, leaves [0, rowsPerParticle) or overlaps another.
  BlockSumTerm(int rowsPerParticle, std::vector<Block> blocks);
  std::string name() const override;
  void evaluate(const Matrix& Y, double alpha, ShapeSpaceEvaluation& out) override;
  bool usesRegularization() const override;
  /// The first block's (the positions').
  ShapeModel* shapeModel() override { return blocks_.empty() ? nullptr : blocks_.front().term->shapeModel(); }
  const std::vector<Block>& blocks() const { return blocks_; }
  /// The energy of each block (unweighted) at the last evaluate().
  const std::vector<double>& blockEnergies() const { return energies_; }

private:
  int rowsPerParticle_;
  std::vector<Block> blocks_;
  std::vector<double> energies_;
  Matrix sub_;
  ShapeSpaceEvaluation part_;
};

/// A^T B computed in fixed column blocks of B (each block one serial Eigen product): the result
/// does not depend on the thread count. A: r x p, B: r x q -> p x q.
Matrix deterministicTransposeProduct(const Matrix& A, const Matrix& B);
/// A B in fixed column blocks of B. A: r x p, B: p x q -> r x q.
Matrix deterministicProduct(const Matrix& A, const Matrix& B);

/// The regularization schedule of the optimization phase (notes §4.9, with the quirk fixed):
/// alpha_t = start (end/start)^(k floor(t/k) / (k floor((T-1)/k))) for t = 0..T-1, so alpha is
/// `start` at t = 0, changes every k iterations and is exactly `end` on the last block.
double regularizationAt(int iteration, int totalIterations, int interval, double start, double end);

}  // namespace pssm
