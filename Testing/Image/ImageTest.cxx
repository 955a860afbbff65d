#include <gtest/gtest.h>

#include <cmath>

#include "SyntheticShapes.h"
#include "pssm/Image/Binary.h"
#include "pssm/Image/FeatureSize.h"
#include "pssm/Image/Geometry.h"
#include "pssm/Image/LevelSet.h"

using namespace pssm;
using namespace pssm::test;

namespace {
double valueAt(const FloatImage3* img, double x, double y, double z) {
  const double p[3] = {x, y, z};
  bool inside = false;
  const double v = interpolateAt<3>(img, p, &inside);
  EXPECT_TRUE(inside) << x << " " << y << " " << z;
  return v;
}
}  // namespace

TEST(Binary, DistinctValuesAndLabelSelection) {
  GridSpec g;
  g.size[0] = g.size[1] = g.size[2] = 16;
  auto img = voxelize(g, sphere(5, 5, 5, 3), 2.0f);
  auto other = voxelize(g, sphere(11, 11, 11, 2), 7.0f);
  img->GetBufferPointer()[0] = 0.0f;
  for (std::size_t i = 0; i < img->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
    if (other->GetBufferPointer()[i] != 0) img->GetBufferPointer()[i] = 7.0f;
  EXPECT_EQ(distinctValues<3>(img.GetPointer()), (std::vector<float>{0.f, 2.f, 7.f}));
  auto two = selectLabel<3>(img.GetPointer(), 2.0f);
  EXPECT_EQ(countForeground<3>(two.GetPointer()), countForeground<3>(voxelize(g, sphere(5, 5, 5, 3)).GetPointer()));
  auto above = thresholdAbove<3>(img.GetPointer(), 2.5f);
  EXPECT_EQ(countForeground<3>(above.GetPointer()), countForeground<3>(other.GetPointer()));
}

TEST(Binary, LargestComponentKeepsTheBiggerBlob) {
  GridSpec g;
  auto big = voxelize(g, sphere(10, 10, 10, 6));
  auto small = voxelize(g, sphere(24, 24, 24, 3));
  auto both = voxelize(g, [&](double x, double y, double z) {
    return std::min(sphere(10, 10, 10, 6)(x, y, z), sphere(24, 24, 24, 3)(x, y, z));
  });
  std::size_t n = 0;
  auto kept = largestComponent<3>(both.GetPointer(), &n);
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(countForeground<3>(kept.GetPointer()), countForeground<3>(big.GetPointer()));
  (void)small;
}

TEST(Binary, FillHolesFillsCavitiesOnly) {
  GridSpec g;
  // shell with a closed cavity, plus a cup open to the border that must stay open
  auto shell = voxelize(g, [](double x, double y, double z) {
    const double r = std::sqrt((x - 15) * (x - 15) + (y - 15) * (y - 15) + (z - 15) * (z - 15));
    return std::max(r - 10, 5 - r);
  });
  std::size_t filled = 0;
  auto full = fillHoles<3>(shell.GetPointer(), &filled);
  const auto solid = voxelize(g, sphere(15, 15, 15, 10));
  EXPECT_EQ(countForeground<3>(full.GetPointer()), countForeground<3>(solid.GetPointer()));
  EXPECT_EQ(filled, countForeground<3>(solid.GetPointer()) - countForeground<3>(shell.GetPointer()));
  // a background channel reaching the border is not a hole
  auto cup = voxelize(g, [](double x, double y, double z) {
    const double r = std::sqrt((x - 15) * (x - 15) + (y - 15) * (y - 15));
    return std::max({r - 10, 5 - r, std::abs(z - 15) - 14.6});
  });
  std::size_t none = 1;
  fillHoles<3>(cup.GetPointer(), &none);
  EXPECT_EQ(none, 0u);
}

TEST(LevelSet, AntialiasIsNegativeInsideAndNearTheTrueSurface) {
  GridSpec g;
  auto b = voxelize(g, sphere(15.3, 15.6, 15.1, 9.4));
  auto ls = antialias<3>(b.GetPointer(), 50, 0.01);
  EXPECT_LT(valueAt(ls.GetPointer(), 15, 15, 15), 0);
  EXPECT_GT(valueAt(ls.GetPointer(), 1, 1, 1), 0);
  // zero crossing along +x: within half a voxel of the analytic radius
  double prev = valueAt(ls.GetPointer(), 15.3, 15.6, 15.1);
  double crossing = -1;
  for (double r = 0.05; r < 14; r += 0.05) {
    const double v = valueAt(ls.GetPointer(), 15.3 + r, 15.6, 15.1);
    if (prev < 0 && v >= 0) {
      crossing = r;
      break;
    }
    prev = v;
  }
  EXPECT_NEAR(crossing, 9.4, 0.5);
}

TEST(LevelSet, SignedDistanceIsPhysicalOnAnisotropicGrids) {
  GridSpec g;
  g.spacing[0] = 0.7;
  g.spacing[1] = 1.0;
  g.spacing[2] = 1.6;
  g.size[0] = 60;
  g.size[1] = 44;
  g.size[2] = 28;
  g.origin[0] = -20.5;
  g.origin[1] = 3.25;
  g.origin[2] = -11;
  const double cx = 0.3, cy = 25, cz = 10, r = 11;
  auto b = voxelize(g, sphere(cx, cy, cz, r));
  auto ls = antialias<3>(b.GetPointer(), 50, 0.01);
  // antialias works in index units: restore the binary's volume as the pipeline does
  ASSERT_TRUE(shiftToVolume<3>(ls.GetPointer(), double(countForeground<3>(b.GetPointer())) * 0.7 * 1.6, 1.0));
  auto dt = signedDistance<3>(ls.GetPointer(), 0.0);
  // the binary's staircase is up to half the coarsest spacing (0.8) away from the sphere
  // deep inside (Maurer far field) the error also includes the half-voxel offset of the nearest
  // opposite voxel centre, up to ~0.7 of the coarsest spacing
  EXPECT_NEAR(valueAt(dt.GetPointer(), cx, cy, cz), -r, 0.7 * 1.6);
  EXPECT_NEAR(valueAt(dt.GetPointer(), cx + 16, cy, cz), 16 - r, 0.8);
  EXPECT_NEAR(valueAt(dt.GetPointer(), cx, cy, cz + 14), 14 - r, 0.8);
  EXPECT_NEAR(valueAt(dt.GetPointer(), cx, cy - 13, cz), 13 - r, 0.8);
  EXPECT_NEAR(interiorVolume<3>(dt.GetPointer()), 4.0 / 3 * M_PI * r * r * r, 0.04 * 4.0 / 3 * M_PI * r * r * r);
}

TEST(LevelSet, GaussianSigmaIsPhysical) {
  GridSpec g;
  g.spacing[0] = 2.0;
  g.size[0] = 64;
  auto img = emptyImage(g);
  FloatImage3::IndexType c = {{32, 16, 16}};
  img->SetPixel(c, 1000.0f);
  auto out = gaussianBlur<3>(img.GetPointer(), 6.0);
  double m0 = 0, m2 = 0;
  for (int i = 0; i < 64; ++i) {
    FloatImage3::IndexType idx = {{i, 16, 16}};
    const double x = (i - 32) * 2.0, v = out->GetPixel(idx);
    m0 += v;
    m2 += v * x * x;
  }
  EXPECT_NEAR(std::sqrt(m2 / m0), 6.0, 0.3);
}

TEST(Geometry, IsotropicGridCoversRotatedInputOnOriginLattice) {
  GridSpec g;
  g.rotationZDegrees = 30;
  g.origin[0] = 3.3;
  g.origin[1] = -7.1;
  g.spacing[2] = 2.5;
  auto img = emptyImage(g);
  const ImageGrid<3> in = gridOf<3>(img.GetPointer());
  const ImageGrid<3> out = isotropicCoveringGrid<3>(in, 0.75);
  EXPECT_TRUE(out.identityDirection());
  for (unsigned d = 0; d < 3; ++d) {
    const double k = out.origin[d] / 0.75;
    EXPECT_NEAR(k, std::round(k), 1e-9);
  }
  for (unsigned corner = 0; corner < 8; ++corner) {
    PhysVec<3> idx;
    for (unsigned d = 0; d < 3; ++d) idx[d] = (corner >> d & 1u) ? double(in.size[d] - 1) : 0.0;
    const PhysVec<3> p = in.physical(idx);
    for (unsigned d = 0; d < 3; ++d) {
      EXPECT_GE(p[d], out.origin[d] - 1e-9);
      EXPECT_LE(p[d], out.origin[d] + 0.75 * double(out.size[d] - 1) + 1e-9);
    }
  }
}

TEST(Geometry, BinaryResamplingKeepsShapeAcrossGrids) {
  GridSpec g;
  g.spacing[0] = 0.6;
  g.spacing[2] = 1.8;
  g.size[0] = 60;
  g.size[2] = 20;
  g.rotationZDegrees = 20;
  g.origin[0] = 5;
  const auto f = ellipsoid(15, 20, 18, 9, 7, 8);
  auto b = voxelize(g, f);
  const ImageGrid<3> out = isotropicCoveringGrid<3>(gridOf<3>(b.GetPointer()), 1.0);
  auto r = resampleBinary<3>(b.GetPointer(), out, 20, 0.01);
  const double vIn = double(countForeground<3>(b.GetPointer())) * 0.6 * 1.8;
  const double vOut = double(countForeground<3>(r.GetPointer()));
  EXPECT_NEAR(vOut / vIn, 1.0, 0.03);
  // every voxel more than 1.5 units from the analytic surface has the right label
  itk::ImageRegionConstIteratorWithIndex<FloatImage3> it(r, r->GetLargestPossibleRegion());
  FloatImage3::PointType p;
  std::size_t wrong = 0;
  for (; !it.IsAtEnd(); ++it) {
    r->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const double d = f(p[0], p[1], p[2]);
    if (std::abs(d) > 1.5 && (d < 0) != (it.Get() > 0.5f)) ++wrong;
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(Geometry, ReflectionMirrorsAboutTheOrigin) {
  GridSpec g;
  g.origin[0] = -12.5;
  g.origin[1] = -3;
  g.origin[2] = -10;
  g.spacing[0] = 0.8;
  auto img = voxelize(g, ellipsoid(-3, 10, 5, 6, 4, 5));
  auto ls = binaryToLevelSet<3>(img.GetPointer());
  auto m = reflectAboutOrigin<3>(ls.GetPointer(), 0);
  for (double x : {-6.0, -3.0, 0.5, 2.0})
    for (double y : {4.0, 10.0})
      EXPECT_FLOAT_EQ(valueAt(m.GetPointer(), -x, y, 5), valueAt(ls.GetPointer(), x, y, 5));
}

TEST(Geometry, CentreOfMassAndBoundingBox) {
  GridSpec g;
  g.origin[2] = 4;
  auto ls = binaryToLevelSet<3>(voxelize(g, sphere(12, 14, 20, 5)).GetPointer());
  PhysVec<3> c{}, lo{}, hi{};
  ASSERT_TRUE(centerOfMassBelow<3>(ls.GetPointer(), 0.0f, c));
  EXPECT_NEAR(c[0], 12, 1e-9);
  EXPECT_NEAR(c[1], 14, 1e-9);
  EXPECT_NEAR(c[2], 20, 1e-9);
  ASSERT_TRUE(boundingBoxBelow<3>(ls.GetPointer(), 0.0f, lo, hi));
  EXPECT_DOUBLE_EQ(lo[0], 8);
  EXPECT_DOUBLE_EQ(hi[0], 16);
}

TEST(FeatureSize, ThinWallAndSphere) {
  GridSpec g;
  g.size[0] = g.size[1] = 40;
  g.size[2] = 30;
  // plate of half thickness 2.2 inside a big sphere-free box
  auto plate = voxelize(g, [](double x, double y, double z) {
    return std::max({std::abs(z - 15) - 2.2, std::abs(x - 20) - 15, std::abs(y - 20) - 15});
  });
  auto dtPlate = signedDistance<3>(antialias<3>(plate.GetPointer(), 50, 0.01).GetPointer(), 0.0);
  const FeatureSizeEstimate e1 = estimateFeatureSize<3>(dtPlate.GetPointer());
  EXPECT_TRUE(e1.insideMin);
  EXPECT_NEAR(e1.localFeatureSize, 2.2, 0.7);
  auto ball = voxelize(g, sphere(20, 20, 15, 8));
  auto dtBall = signedDistance<3>(antialias<3>(ball.GetPointer(), 50, 0.01).GetPointer(), 0.0);
  const FeatureSizeEstimate e2 = estimateFeatureSize<3>(dtBall.GetPointer());
  // a sphere of radius 8 has no feature below 4 voxels (the range where auto sigma uses it)
  EXPECT_GE(e2.localFeatureSize, 4.0);
  // a gap of half width 1.8 between two slabs: the feature is outside the shape
  auto gap = voxelize(g, [](double x, double y, double z) {
    return std::max({1.8 - std::abs(z - 15), std::abs(z - 15) - 9, std::abs(x - 20) - 15, std::abs(y - 20) - 15});
  });
  auto dtGap = signedDistance<3>(antialias<3>(gap.GetPointer(), 50, 0.01).GetPointer(), 0.0);
  const FeatureSizeEstimate e3 = estimateFeatureSize<3>(dtGap.GetPointer());
  EXPECT_FALSE(e3.insideMin);
  EXPECT_NEAR(e3.localFeatureSize, 1.8, 0.7);
}

TEST(Binary, ComponentCounting) {
  GridSpec g;
  auto two = voxelize(g, [](double x, double y, double z) {
    return std::min(sphere(8, 8, 8, 4)(x, y, z), sphere(22, 22, 22, 4)(x, y, z));
  });
  EXPECT_EQ(countComponentsBelow<3>(binaryToLevelSet<3>(two.GetPointer()).GetPointer(), 0.0f), 2u);
}
