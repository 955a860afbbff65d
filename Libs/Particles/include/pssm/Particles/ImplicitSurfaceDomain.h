#pragma once
// The zero level set of a distance transform (negative inside, positive outside) as a particle
// domain. The DT, extended by kPad voxels of linear extrapolation on every side, is interpolated
// with an interpolating cubic B-spline (Unser's recursive prefilter), so value,
// gradient and Hessian are exact derivatives of one C2 function: Newton projection converges
// quadratically and finite-difference checks of the derivatives hold to rounding. See
// docs/algorithms/implicit-domain.md. No ITK in this header: images are read in the .cxx.
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "pssm/Particles/ScalarGrid.h"
#include "pssm/Particles/SurfaceDomain.h"

namespace pssm {

struct ImplicitDomainOptions {
  /// Half-width of the narrow band in voxels of the smallest spacing: a point with
  /// |phi| >= narrowBand * spacing is outside the domain. <= 0: no band (whole image).
  double narrowBand = 4.0;
  /// Newton projection stops when |phi| < projectionTolerance * spacing.
  double projectionTolerance = 1e-5;
  int maxNewtonIterations = 50;
  /// Gaussian smoothing, sigma in voxels of the smallest spacing, of the field that
  /// principalCurvatures() (and so curvatureMagnitude()) differentiate: the Hessian of a DT made
  /// from a binary segmentation is voxel noise (the reference system also uses sigma = 2 voxels
  /// for its Hessians). 0: curvatures of the DT spline itself. The smoothed spline is built on
  /// the first curvature query (thread-safe), so runs without adaptivity never pay for it.
  /// value/gradient/hessian/normal/normalJacobian/projection always use the unsmoothed DT.
  double curvatureSmoothing = 2.0;
  /// Fixed direction (normalized internally) used by firstParticle(): among the zero-crossing
  /// voxels, the one farthest along it (measured from the image origin, so translated copies of
  /// an image pick the same voxel; ties: raster order) whose projection is valid is chosen.
  /// Empty: (1,...,1)/sqrt(D).
  std::vector<double> firstParticleDirection;
};

template <unsigned D>
class ImplicitSurfaceDomain final : public SurfaceDomain<D> {
public:
  using typename SurfaceDomain<D>::Point;
  using typename SurfaceDomain<D>::Mat;
  using typename SurfaceDomain<D>::Curvatures;

  /// From a distance-transform image file (any format ImageIO reads, dimension D). Throws
  /// IOError (unreadable, wrong dimension), InvalidArgument naming the file (non-finite values,
  /// fewer than 4 voxels on an axis, no sign change).
  explicit ImplicitSurfaceDomain(const std::string& dtPath, ImplicitDomainOptions options = {});
  /// From an in-memory grid; `subject` names it in error messages.
  explicit ImplicitSurfaceDomain(const ScalarGrid<D>& dt, ImplicitDomainOptions options = {},
                                 const std::string& subject = "distance transform");
  ~ImplicitSurfaceDomain() override;

  /// Interpolated DT value at a physical point (mirror boundary outside the image).
  double value(const Point& x) const;
  /// d phi / dx (physical units).
  Point gradient(const Point& x) const;
  /// d2 phi / dx2 (symmetric D x D).
  Mat hessian(const Point& x) const;
  /// Value, gradient and Hessian in one pass (any output pointer may be null).
  void evaluate(const Point& x, double* value, Point* gradient, Mat* hessian) const;

  bool tryProject(const Point& x, Point& out) const override;
  Point normal(const Point& x) const override;
  Mat normalJacobian(const Point& x) const override;
  Curvatures principalCurvatures(const Point& x) const override;
  bool isInside(const Point& x) const override;
  double clampStep(const Point& x, const Point& step) const override;
  Point firstParticle() const override;
  /// The zero-crossing voxels projected onto the surface (an even subsample when more).
  std::vector<Point> surfaceSamples(std::size_t maxCount) const override;
  Point lowerBound() const override { return lower_; }
  Point upperBound() const override { return upper_; }
  double spacing() const override { return minSpacing_; }

  const ImplicitDomainOptions& options() const { return options_; }
  /// Voxels of linear extrapolation added on every side before the B-spline decomposition, so
  /// that the decomposition's mirror boundary does not distort the field inside the image.
  static constexpr int kPad = 4;
  /// Geometry of the input image (values empty).
  const ScalarGrid<D>& geometry() const { return geometry_; }
  /// The padded B-spline coefficient grid (size + 2*kPad per axis).
  const ScalarGrid<D>& coefficients() const { return coeff_; }
  /// Number of zero-crossing voxels found at construction (candidates for firstParticle).
  std::size_t zeroCrossingCount() const { return crossings_.size(); }

private:
  void initialize(const ScalarGrid<D>& dt, const std::string& subject);
  bool isInsideImage(const Point& x) const;

  ImplicitDomainOptions options_;
  ScalarGrid<D> geometry_;       // input image geometry, no values
  ScalarGrid<D> coeff_;          // cubic B-spline coefficients of the padded DT
  std::uint64_t serial_ = 0;     // unique per constructed coefficient set (evaluate's memo)
  // Smoothed spline for curvatures, built once on first use from the DT values, which are
  // recovered exactly from coeff_ (no second copy of the image is kept).
  const ScalarGrid<D>& curvatureCoefficients() const;
  mutable std::once_flag curvOnce_;
  mutable ScalarGrid<D> curvCoeff_;
  MatrixD<D> indexFromPhysical_; // u = indexFromPhysical_ * (x - origin)
  Point lower_, upper_;
  double minSpacing_ = 1;
  double band_ = 0;              // physical band half-width (infinity when off)
  std::vector<std::size_t> crossings_;  // linear indices of voxels with a sign change, raster order
};

extern template class ImplicitSurfaceDomain<2>;
extern template class ImplicitSurfaceDomain<3>;

}  // namespace pssm
