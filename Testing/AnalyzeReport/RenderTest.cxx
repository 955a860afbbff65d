// The software renderer: silhouette areas, orientation, colours and PNG output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pssm/Analyze/Reconstruction.h"
#include "pssm/Analyze/Render.h"
#include "pssm/Common/Exceptions.h"

using namespace pssm;

namespace {
RenderOptions plain(int size, int ss) {
  RenderOptions o;
  o.width = o.height = size;
  o.supersample = ss;
  o.margin = 0.0;
  return o;
}
}  // namespace

TEST(Render, UnitSphereSilhouetteArea) {
  const TriangleMesh sphere = icosphereMesh(5);
  RenderFraming f;  // centre 0, half extent 1: radius = half the image side
  for (int ss : {1, 3}) {
    const RenderedImage img = renderMesh(sphere, Eigen::VectorXd(), {}, RenderView(), f, plain(200, ss));
    const double expected = M_PI * 100.0 * 100.0;
    EXPECT_NEAR(img.coveredPixels / expected, 1.0, 0.02) << "supersample " << ss;
  }
}

TEST(Render, EllipsoidAreaDependsOnView) {
  TriangleMesh e = icosphereMesh(5);
  e.V.col(0) *= 0.8;
  e.V.col(1) *= 0.5;
  e.V.col(2) *= 0.25;
  const std::vector<RenderView> views = principalViews(e);
  ASSERT_EQ(views.size(), 3u);
  RenderFraming f;
  const double px = 100.0;  // pixels per unit
  const double areas[3] = {M_PI * 0.8 * 0.5, M_PI * 0.8 * 0.25, M_PI * 0.5 * 0.25};  // front, side, top
  for (int v = 0; v < 3; ++v) {
    const RenderedImage img = renderMesh(e, Eigen::VectorXd(), {}, views[v], f, plain(200, 2));
    EXPECT_NEAR(img.coveredPixels / (areas[v] * px * px), 1.0, 0.03) << views[v].name;
  }
}

TEST(Render, ImageIsNotMirroredAndColoursFollowValues) {
  TriangleMesh s = icosphereMesh(3);
  s.V *= 0.3;
  s.V.col(0).array() += 0.5;  // right half, camera x = world x in the default view
  s.V.col(1).array() += 0.5;  // upper half
  Eigen::VectorXd val = Eigen::VectorXd::Constant(s.numVertices(), 1.0);  // all red
  RenderOptions o = plain(100, 1);
  o.ambient = 1.0;  // flat colour
  const RenderedImage img = renderMesh(s, val, {-1, 1}, RenderView(), RenderFraming(), o);
  auto px = [&](int x, int y, int k) { return int(img.rgb[(size_t(y) * 100 + x) * 3 + k]); };
  EXPECT_EQ(px(75, 25, 0), int(std::lround(divergingColour(1.0).x() * 255)));  // upper right: surface
  EXPECT_EQ(px(75, 25, 1), int(std::lround(divergingColour(1.0).y() * 255)));
  EXPECT_EQ(px(25, 75, 0), 255);  // lower left: background
  EXPECT_EQ(px(25, 75, 1), 255);
  EXPECT_GT(divergingColour(1.0).x(), divergingColour(1.0).z());   // red
  EXPECT_GT(divergingColour(-1.0).z(), divergingColour(-1.0).x());  // blue
  EXPECT_NEAR(divergingColour(0.0).minCoeff(), 0.97, 1e-12);         // white-ish
  EXPECT_THROW(renderMesh(s, Eigen::VectorXd::Zero(3), {}, RenderView(), RenderFraming(), o), InvalidArgument);
}

TEST(Render, WritesPng) {
  const std::string path = std::string(PSSM_BINARY_DIR) + "/Testing/AnalyzeReport/render-test.png";
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  RenderOptions o = plain(64, 1);
  o.height = 48;
  writePng(path, renderMesh(icosphereMesh(2), Eigen::VectorXd(), {}, RenderView(), RenderFraming(), o));
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24];
  ASSERT_TRUE(in.read(reinterpret_cast<char*>(h), 24));
  EXPECT_EQ(h[0], 0x89);
  EXPECT_EQ(h[1], 'P');
  EXPECT_EQ((h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19], 64);  // IHDR width
  EXPECT_EQ((h[20] << 24) | (h[21] << 16) | (h[22] << 8) | h[23], 48);  // IHDR height
}
