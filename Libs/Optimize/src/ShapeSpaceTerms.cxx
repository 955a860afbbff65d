#include "pssm/Optimize/ShapeSpaceTerms.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
constexpr Eigen::Index kBlock = 16;

/// Eigen's own parallel products choose block sizes from the thread count; keep them serial.
struct SerialEigen {
  int saved;
  SerialEigen() : saved(Eigen::nbThreads()) { Eigen::setNbThreads(1); }
  ~SerialEigen() { Eigen::setNbThreads(saved); }
};
}  // namespace

/// out = op(A) * B, computed in fixed column blocks of B so the result does not depend on the
/// thread count; op(A) is A or A^T.
template <class OpA>
static Matrix blockedProduct(const OpA& opA, const Matrix& B) {
  SerialEigen serial;
  Matrix out(opA.rows(), B.cols());
  const Eigen::Index blocks = (B.cols() + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const Eigen::Index c0 = b * kBlock, n = std::min(kBlock, B.cols() - c0);
    out.middleCols(c0, n).noalias() = opA * B.middleCols(c0, n);
  }
  return out;
}

Matrix deterministicTransposeProduct(const Matrix& A, const Matrix& B) { return blockedProduct(A.transpose(), B); }

Matrix deterministicProduct(const Matrix& A, const Matrix& B) { return blockedProduct(A, B); }

void MeanShapeModel::residuals(const Matrix& Y, Matrix& R) {
  const Vector mean = Y.rowwise().mean();
  R = Y.colwise() - mean;
}

EnsembleEntropyTerm::EnsembleEntropyTerm(std::shared_ptr<ShapeModel> model) : model_(std::move(model)) {
  if (!model_) throw InvalidArgument("EnsembleEntropyTerm: no shape model");
}

void EnsembleEntropyTerm::evaluate(const Matrix& Y, double alpha, ShapeSpaceEvaluation& out) {
  if (!(alpha > 0)) throw InvalidArgument("ensemble entropy: the regularization must be > 0");
  SerialEigen serial;  // the eigensolver's blocked updates must not depend on the thread count
  const Eigen::Index N = Y.cols(), rows = Y.rows();
  model_->residuals(Y, residual_);
  const Matrix& R = residual_;
  if (N < 2) {  // one shape: no ensemble statistics
    out.energy = 0;
    out.gradient = Matrix::Zero(rows, N);
    out.curvature = Vector::Zero(N);
    return;
  }
  const double scale = 1.0 / double(N - 1);
  double energy = 0;
  if (N <= rows) {
    // dual: K = R^T R/(N-1), gradient R (K + alpha I)^-1, curvature diag((K + alpha I)^-1)
    Matrix K = deterministicTransposeProduct(R, R) * scale;
    Eigen::SelfAdjointEigenSolver<Matrix> eig(K);
    if (eig.info() != Eigen::Success) throw NumericalError("ensemble entropy: eigen-decomposition failed");
    Vector lam = eig.eigenvalues().cwiseMax(0.0);
    Vector inv = (lam.array() + alpha).inverse();
    const Matrix& U = eig.eigenvectors();
    Matrix P = deterministicProduct(U * inv.asDiagonal(), U.transpose());
    out.gradient = deterministicProduct(R, P);
    out.curvature = P.diagonal();
    energy = (lam.array() + alpha).log().sum();
  } else {
    // primal (few rows): C = R R^T/(N-1), gradient (C + alpha I)^-1 R
    Matrix C = deterministicProduct(R, R.transpose()) * scale;
    Eigen::SelfAdjointEigenSolver<Matrix> eig(C);
    if (eig.info() != Eigen::Success) throw NumericalError("ensemble entropy: eigen-decomposition failed");
    Vector lam = eig.eigenvalues().cwiseMax(0.0);
    Vector inv = (lam.array() + alpha).inverse();
    const Matrix& V = eig.eigenvectors();
    Matrix Q = deterministicProduct(V * inv.asDiagonal(), V.transpose());
    out.gradient = deterministicProduct(Q, R);
    // diag of (K + alpha I)^-1 = (1 - diag(R^T Q R)/(N-1)) / alpha  (push-through identity)
    Matrix QR = out.gradient;
    out.curvature.resize(N);
    for (Eigen::Index n = 0; n < N; ++n) out.curvature[n] = (1.0 - scale * R.col(n).dot(QR.col(n))) / alpha;
    energy = (lam.array() + alpha).log().sum() + double(N - rows) * std::log(alpha);
  }
  out.energy = 0.5 * double(N - 1) * energy;
  model_->residualGradientToShape(out.gradient);
  if (!std::isfinite(out.energy) || !out.gradient.allFinite())
    throw NumericalError("ensemble entropy: non-finite energy or gradient (alpha " + std::to_string(alpha) + ")");
}

MeanEnergyTerm::MeanEnergyTerm(std::shared_ptr<ShapeModel> model) : model_(std::move(model)) {
  if (!model_) throw InvalidArgument("MeanEnergyTerm: no shape model");
}

void MeanEnergyTerm::evaluate(const Matrix& Y, double, ShapeSpaceEvaluation& out) {
  model_->residuals(Y, residual_);
  out.energy = 0.5 * residual_.squaredNorm();
  out.gradient = residual_;
  model_->residualGradientToShape(out.gradient);
  out.curvature = Vector::Ones(Y.cols());
}

BlockSumTerm::BlockSumTerm(int rowsPerParticle, std::vector<Block> blocks)
    : rowsPerParticle_(rowsPerParticle), blocks_(std::move(blocks)) {
  if (rowsPerParticle_ < 1 || blocks_.empty()) throw InvalidArgument("BlockSumTerm: no rows or no blocks");
  std::vector<int> used(std::size_t(rowsPerParticle_), 0);
  for (const auto& b : blocks_) {
    if (!b.term) throw InvalidArgument("BlockSumTerm: a block has no term");
    if (b.offset < 0 || b.rows < 1 || b.offset + b.rows > rowsPerParticle_)
      throw InvalidArgument("BlockSumTerm: block rows [" + std::to_string(b.offset) + ", " +
                            std::to_string(b.offset + b.rows) + ") outside the " + std::to_string(rowsPerParticle_) +
                            " rows per particle");
    if (!(b.weight >= 0) || !std::isfinite(b.weight)) throw InvalidArgument("BlockSumTerm: weight must be finite and >= 0");
    for (int r = b.offset; r < b.offset + b.rows; ++r)
      if (used[std::size_t(r)]++) throw InvalidArgument("BlockSumTerm: blocks overlap at row " + std::to_string(r));
  }
}

std::string BlockSumTerm::name() const {
  std::string n;
  for (const auto& b : blocks_) n += (n.empty() ? "" : "+") + b.term->name();
  return n;
}

bool BlockSumTerm::usesRegularization() const {
  for (const auto& b : blocks_)
    if (b.term->usesRegularization()) return true;
  return false;
}

void BlockSumTerm::evaluate(const Matrix& Y, double alpha, ShapeSpaceEvaluation& out) {
  if (Y.rows() % rowsPerParticle_ != 0)
    throw InvalidArgument("BlockSumTerm: " + std::to_string(Y.rows()) + " rows are not a multiple of " +
                          std::to_string(rowsPerParticle_));
  const Eigen::Index particles = Y.rows() / rowsPerParticle_, N = Y.cols();
  out.energy = 0;
  out.gradient = Matrix::Zero(Y.rows(), N);
  out.curvature = Vector::Zero(N);
  energies_.assign(blocks_.size(), 0.0);
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const Block& b = blocks_[k];
    sub_.resize(particles * b.rows, N);
    for (Eigen::Index p = 0; p < particles; ++p)
      sub_.middleRows(p * b.rows, b.rows) = Y.middleRows(p * rowsPerParticle_ + b.offset, b.rows);
    b.term->evaluate(sub_, alpha, part_);
    energies_[k] = part_.energy;
    out.energy += b.weight * part_.energy;
    for (Eigen::Index p = 0; p < particles; ++p)
      out.gradient.middleRows(p * rowsPerParticle_ + b.offset, b.rows) = b.weight * part_.gradient.middleRows(p * b.rows, b.rows);
    out.curvature += b.weight * part_.curvature;
  }
}

double regularizationAt(int t, int T, int k, double start, double end) {
  if (k < 1) k = 1;
  const int lastBlock = k * ((T - 1) / k);
  if (T <= 1 || lastBlock <= 0) return T <= 1 ? end : start;
  const int block = k * (std::min(std::max(t, 0), T - 1) / k);
  const double f = double(block) / double(lastBlock);
  return start * std::pow(end / start, f);
}

}  // namespace pssm
