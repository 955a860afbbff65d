// alignSurfaces (pssm/Optimize/SurfaceAlignment.h, issue 9): every shape's surface samples are
// aligned onto shape 0's by ICP from the identity and the principal-axes matches. Asymmetric
// shapes (an ellipse / ellipsoid with a bump) under known similarity transforms, resampled
// differently from shape 0 so that no sample has an exact partner: the returned transform must
// undo the known one (rotation < 1 degree, translation < 1% of the size, scale within 1% with
// scaling on; exactly orthonormal with scaling off).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Types.h"
#include "pssm/Optimize/SurfaceAlignment.h"

using namespace pssm;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

/// Ellipse (20, 11) with a radial bump of height 4 at angle 0.8 rad (no symmetry left), centred at c.
PositionsD<2> bumpyEllipse(int n, double offset, const PointD<2>& c) {
  PositionsD<2> P(n, 2);
  for (int k = 0; k < n; ++k) {
    const double a = offset + 2 * kPi * k / n;
    double da = std::remainder(a - 0.8, 2 * kPi);
    const PointD<2> e(20 * std::cos(a), 11 * std::sin(a));
    P.row(k) = (c + e * (1 + 4.0 / e.norm() * std::exp(-da * da / (2 * 0.25 * 0.25)))).transpose();
  }
  return P;
}

/// Ellipsoid (20, 13, 9) with a radial bump of height 4 towards (0.5, 0.6, 0.62), Fibonacci-sampled.
PositionsD<3> bumpyEllipsoid(int n, double twist, const PointD<3>& c) {
  PositionsD<3> P(n, 3);
  const Vector3 bump = Vector3(0.5, 0.6, 0.62).normalized();
  const double golden = kPi * (1 + std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = twist + golden * (i + 0.5);
    const Vector3 u(r * std::cos(phi), r * std::sin(phi), z);
    const Vector3 e = u.cwiseProduct(Vector3(20, 13, 9));
    const double ang = std::acos(std::clamp(e.normalized().dot(bump), -1.0, 1.0));
    P.row(i) = (c + e * (1 + 4.0 / e.norm() * std::exp(-ang * ang / (2 * 0.3 * 0.3)))).transpose();
  }
  return P;
}

/// A hand-like outline: ellipse (16, 10) with four narrow radial fingers towards the top whose
/// lengths are given (star-shaped, sampled uniformly in angle), centred at c.
PositionsD<2> fingeredEllipse(int n, double offset, const PointD<2>& c, const std::vector<double>& lengths) {
  PositionsD<2> P(n, 2);
  const double at[4] = {0.9, 1.35, 1.8, 2.25};
  for (int k = 0; k < n; ++k) {
    const double a = offset + 2 * kPi * k / n;
    const PointD<2> e(16 * std::cos(a), 10 * std::sin(a));
    double extra = 0;
    for (int f = 0; f < 4; ++f) {
      const double da = std::remainder(a - at[f], 2 * kPi);
      extra += lengths[std::size_t(f)] * std::exp(-da * da / (2 * 0.09 * 0.09));
    }
    P.row(k) = (c + e * (1 + extra / e.norm())).transpose();
  }
  return P;
}

template <unsigned D>
TransformD<D> similarity(double s, const MatrixD<D>& R, const PointD<D>& t) {
  TransformD<D> T = TransformD<D>::Identity();
  T.template topLeftCorner<int(D), int(D)>() = s * R;
  T.template topRightCorner<int(D), 1>() = t;
  return T;
}

template <unsigned D>
PositionsD<D> apply(const TransformD<D>& T, const PositionsD<D>& P) {
  PositionsD<D> Q(P.rows(), int(D));
  for (Eigen::Index i = 0; i < P.rows(); ++i) Q.row(i) = applyTransform<D>(T, P.row(i).transpose()).transpose();
  return Q;
}

MatrixD<2> rot2(double a) {
  MatrixD<2> R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

struct Residual {
  double angleDeg, translation, scale, orthonormality;
};

/// E = toReference * known: the identity when the alignment undid the known transform.
template <unsigned D>
Residual residual(const TransformD<D>& toReference, const TransformD<D>& known, const PointD<D>& centroid0) {
  const TransformD<D> E = toReference * known;
  const MatrixD<D> L = E.template topLeftCorner<int(D), int(D)>();
  const double s = std::pow(std::abs(L.determinant()), 1.0 / D);
  const MatrixD<D> R = L / s;
  double angle;
  if constexpr (D == 2) angle = std::abs(std::atan2(R(1, 0), R(0, 0)));
  else angle = std::acos(std::clamp((R.trace() - 1) / 2, -1.0, 1.0));
  const MatrixD<D> Lr = toReference.template topLeftCorner<int(D), int(D)>();
  const double orth = (Lr.transpose() * Lr - MatrixD<D>::Identity()).cwiseAbs().maxCoeff();
  return {angle / kDeg, (applyTransform<D>(E, centroid0) - centroid0).norm(), s, orth};
}
}  // namespace

TEST(SurfaceAlignment, RecoversKnownSimilarities2D) {
  const PointD<2> c0(40, 30);
  std::vector<PositionsD<2>> samples{bumpyEllipse(2000, 0, c0)};
  const double size = 48;  // extent along the major axis
  struct Case {
    double angleDeg, scale;
    PointD<2> t;
  };
  const std::vector<Case> cases{{35, 1.0, {5, -3}}, {135, 1.25, {-20, 14}}, {-170, 0.8, {8, 22}}, {100, 1.1, {-3, -9}}};
  std::vector<TransformD<2>> known;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    known.push_back(similarity<2>(cases[k].scale, rot2(cases[k].angleDeg * kDeg), cases[k].t));
    samples.push_back(apply<2>(known.back(), bumpyEllipse(1700 + 100 * int(k), 0.37 * double(k + 1), c0)));
  }
  const SurfaceAlignmentResult<2> al = alignSurfaces<2>(samples, true);
  ASSERT_EQ(al.toReference.size(), samples.size());
  EXPECT_TRUE(al.toReference[0].isIdentity(0));
  for (std::size_t k = 0; k < cases.size(); ++k) {
    // toReference maps the copy's frame to shape 0's: its inverse is the known transform
    const Residual r = residual<2>(al.toReference[k + 1], known[k], c0);
    std::cout << "[measure] 2D " << cases[k].angleDeg << " deg x" << cases[k].scale << ": angle error " << r.angleDeg
              << " deg, translation error " << r.translation << ", scale " << r.scale << ", rms " << al.rms[k + 1]
              << ", iterations " << al.iterations[k + 1] << "\n";
    EXPECT_LT(r.angleDeg, 1.0) << k;
    EXPECT_LT(r.translation, 0.01 * size) << k;
    EXPECT_NEAR(r.scale, 1.0, 0.01) << k;
    EXPECT_TRUE(al.converged[k + 1]) << k;
  }
}

// Shapes that differ (fingers of other lengths), half of them turned by 90 degrees, scaled and
// shifted: ICP with a free scale shrank the turned copies onto part of shape 0 (scale 0.05-0.5
// on the 2D fingers cohort) and the identity start won; with the scale kept at the centroid-size
// ratio and trimmed pairs the rotation is recovered to within the shapes' own disagreement.
TEST(SurfaceAlignment, TurnedShapesThatDifferKeepTheirScale2D) {
  const PointD<2> c0(0, 0);
  std::vector<PositionsD<2>> samples{fingeredEllipse(2400, 0, c0, {26, 34, 31, 22})};
  const std::vector<std::vector<double>> lengths{{22, 37, 29, 25}, {29, 31, 34, 19}, {24, 36, 28, 24}, {28, 35, 33, 20}};
  std::vector<TransformD<2>> known;
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    const double turn = k % 2 == 0 ? 90 : -90;
    known.push_back(similarity<2>(1.15, rot2(turn * kDeg), PointD<2>(40, 25)));
    samples.push_back(apply<2>(known.back(), fingeredEllipse(2000 + 100 * int(k), 0.3 * double(k + 1), c0, lengths[k])));
  }
  const SurfaceAlignmentResult<2> al = alignSurfaces<2>(samples, true);
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    const Residual r = residual<2>(al.toReference[k + 1], known[k], c0);
    std::cout << "[measure] 2D fingers turned: angle error " << r.angleDeg << " deg, translation error " << r.translation
              << ", scale " << r.scale << ", rms " << al.rms[k + 1] << "\n";
    EXPECT_LT(r.angleDeg, 3.0) << k;
    EXPECT_NEAR(r.scale, 1.0, 0.05) << k;
    EXPECT_LT(r.translation, 2.0) << k;
  }
}

TEST(SurfaceAlignment, RecoversKnownSimilarities3D) {
  const PointD<3> c0(40, 38, 41);
  std::vector<PositionsD<3>> samples{bumpyEllipsoid(3000, 0, c0)};
  const double size = 48;
  struct Case {
    double angleDeg;
    Vector3 axis;
    double scale;
    PointD<3> t;
  };
  const std::vector<Case> cases{{120, {1, 1, 0}, 1.0, {4, -6, 3}},
                                {170, {0, 0.3, 1}, 1.2, {-15, 10, 2}},
                                {95, {1, -2, 0.5}, 0.85, {9, 5, -12}},
                                {40, {0.2, 1, 0.1}, 1.0, {0, 0, 0}}};
  std::vector<TransformD<3>> known;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const MatrixD<3> R = Eigen::AngleAxisd(cases[k].angleDeg * kDeg, cases[k].axis.normalized()).toRotationMatrix();
    known.push_back(similarity<3>(cases[k].scale, R, cases[k].t));
    samples.push_back(apply<3>(known.back(), bumpyEllipsoid(500 + 50 * int(k), 0.41 * double(k + 1), c0)));
  }
  const SurfaceAlignmentResult<3> al = alignSurfaces<3>(samples, true);
  EXPECT_TRUE(al.toReference[0].isIdentity(0));
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Residual r = residual<3>(al.toReference[k + 1], known[k], c0);
    std::cout << "[measure] 3D " << cases[k].angleDeg << " deg x" << cases[k].scale << ": angle error " << r.angleDeg
              << " deg, translation error " << r.translation << ", scale " << r.scale << ", rms " << al.rms[k + 1]
              << ", iterations " << al.iterations[k + 1] << "\n";
    EXPECT_LT(r.angleDeg, 1.0) << k;
    EXPECT_LT(r.translation, 0.01 * size) << k;
    EXPECT_NEAR(r.scale, 1.0, 0.01) << k;
  }
}

TEST(SurfaceAlignment, RigidWithoutScalingKeepsScaleExactlyOne) {
  const PointD<3> c0(10, -5, 3);
  std::vector<PositionsD<3>> samples{bumpyEllipsoid(3000, 0, c0)};
  const MatrixD<3> R1 = Eigen::AngleAxisd(150 * kDeg, Vector3(0.3, -1, 0.4).normalized()).toRotationMatrix();
  const MatrixD<3> R2 = Eigen::AngleAxisd(60 * kDeg, Vector3(1, 0, 0)).toRotationMatrix();
  const TransformD<3> k1 = similarity<3>(1.0, R1, PointD<3>(7, 3, -2));
  const TransformD<3> k2 = similarity<3>(1.1, R2, PointD<3>(-4, 0, 6));  // scaled: scaling off must not follow
  samples.push_back(apply<3>(k1, bumpyEllipsoid(500, 0.5, c0)));
  samples.push_back(apply<3>(k2, bumpyEllipsoid(500, 0.9, c0)));
  const SurfaceAlignmentResult<3> al = alignSurfaces<3>(samples, false);
  const Residual r1 = residual<3>(al.toReference[1], k1, c0);
  std::cout << "[measure] 3D rigid 150 deg: angle error " << r1.angleDeg << " deg, translation error " << r1.translation
            << ", scale " << r1.scale << "\n";
  EXPECT_LT(r1.angleDeg, 1.0);
  EXPECT_LT(r1.translation, 0.01 * 48);
  EXPECT_NEAR(r1.scale, 1.0, 1e-9);
  EXPECT_LT(r1.orthonormality, 1e-9);
  // the scaled copy: the transform stays a rotation (scale exactly 1)
  const Residual r2 = residual<3>(al.toReference[2], k2, c0);
  EXPECT_LT(r2.orthonormality, 1e-9);
  EXPECT_NEAR(r2.scale, 1.1, 1e-9);  // E = toReference * k2 keeps k2's scale
}

TEST(SurfaceAlignment, IdenticalShapesGiveTheIdentity) {
  const PositionsD<2> P2 = bumpyEllipse(800, 0, PointD<2>(3, 4));
  const SurfaceAlignmentResult<2> a2 = alignSurfaces<2>({P2, P2, P2}, true);
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_TRUE(a2.toReference[s].isIdentity(1e-9)) << s << "\n" << a2.toReference[s];
    EXPECT_NEAR(a2.rms[s], 0.0, 1e-9) << s;
  }
  const PositionsD<3> P3 = bumpyEllipsoid(1500, 0, PointD<3>(-2, 5, 1));
  const SurfaceAlignmentResult<3> a3 = alignSurfaces<3>({P3, P3}, false);
  EXPECT_TRUE(a3.toReference[1].isIdentity(1e-9)) << a3.toReference[1];
  EXPECT_NEAR(a3.rms[1], 0.0, 1e-9);
  // one shape: nothing to align
  EXPECT_TRUE(alignSurfaces<3>({P3}, true).toReference[0].isIdentity(0));
}

TEST(SurfaceAlignment, TooFewSamplesIsAnExactError) {
  const PositionsD<2> P = bumpyEllipse(100, 0, PointD<2>(0, 0));
  PositionsD<2> few(2, 2);
  few << 0, 0, 1, 1;
  try {
    alignSurfaces<2>({P, few}, true);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "surface alignment: shape 1 has 2 surface samples, fewer than 3");
  }
  PositionsD<3> three(3, 3);
  three << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  try {
    alignSurfaces<3>({bumpyEllipsoid(200, 0, PointD<3>::Zero()), three}, false);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "surface alignment: shape 1 has 3 surface samples, fewer than 4");
  }
}
