#include "SurfaceFeatures.h"

#include <algorithm>
#include <cmath>

#include "pssm/Common/Exceptions.h"

namespace pssm {

SurfaceFieldFeature::SurfaceFieldFeature(std::vector<std::shared_ptr<const SurfaceFields>> fields, Options options)
    : fields_(std::move(fields)), options_(std::move(options)) {
  for (std::size_t d = 0; d < fields_.size(); ++d) {
    if (!fields_[d]) throw InvalidArgument("surface field feature: domain " + std::to_string(d) + " has no fields");
    rows_ = std::max(rows_, fields_[d]->numFields());
  }
  if (fields_.empty() || rows_ == 0) throw InvalidArgument("surface field feature: no fields");
  for (const Vector& s : options_.scales)
    if (s.size() != rows_)
      throw InvalidArgument("surface field feature: " + std::to_string(s.size()) + " scales for " +
                            std::to_string(rows_) + " rows");
}

Vector SurfaceFieldFeature::values(int dom, const PointD<3>& x) const {
  const SurfaceFields& F = fields(dom);
  Vector v(F.numFields());
  Matrix G(F.numFields(), 3);
  F.evaluate(x, options_.gradient, v, G);
  return v;
}

void SurfaceFieldFeature::prepare(const ParticleSystem<3>& system) const {
  guess_.resize(std::size_t(system.numDomains()));
  for (int dom = 0; dom < system.numDomains(); ++dom)
    guess_[std::size_t(dom)].resize(std::size_t(system.numParticles(system.typeOf(dom))), -1);
}

void SurfaceFieldFeature::evaluate(const ParticleSystem<3>& system, int dom, int i, Eigen::Ref<Vector> f,
                                   Eigen::Ref<Matrix> J) const {
  const SurfaceFields& F = fields(dom);
  const Vector& sc = options_.scales.at(std::size_t(system.typeOf(dom)));
  const PointD<3> x = system.localPosition(dom, i);
  const int K = F.numFields();
  thread_local Vector v;
  thread_local Matrix G;
  v.resize(K);
  G.resize(K, 3);
  // build() evaluates each domain on one thread, after prepare(): its guesses are its own
  const bool guessed = std::size_t(dom) < guess_.size() && std::size_t(i) < guess_[std::size_t(dom)].size();
  const int face = guessed ? F.surface().locateNear(x, guess_[std::size_t(dom)][std::size_t(i)]) : F.surface().locate(x);
  if (guessed) guess_[std::size_t(dom)][std::size_t(i)] = face;
  if (face < 0) throw NumericalError("surface field feature: particle " + std::to_string(i) + " of domain " +
                                     std::to_string(dom) + " is not at a finite position");
  F.evaluate(x, face, options_.gradient, v, G);
  if (options_.applyLog) {
    const double h = F.surface().meanEdge();
    for (int k = 0; k < K; ++k) {
      const double d = std::max(0.0, v[k]) + h;
      G.row(k) /= d;
      v[k] = std::log(d);
    }
  }
  const PointD<3> n = system.domain(dom).normal(x);
  const MatrixD<3> P = MatrixD<3>::Identity() - n * n.transpose();
  f.setZero();
  J.setZero();
  f.head(K) = sc.head(K).cwiseProduct(v);
  J.topRows(K) = sc.head(K).asDiagonal() * (G * P);
}

}  // namespace pssm
