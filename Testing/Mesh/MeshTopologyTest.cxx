#include <gtest/gtest.h>

#include "MeshShapes.h"
#include "pssm/Mesh/MeshTopology.h"

namespace pssm {
namespace {

TEST(MeshTopology, IcosphereCounts) {
  const TriangleMesh m = testing::icosphere(8);
  MeshTopology t(m);
  EXPECT_EQ(t.numVertices(), 642);
  EXPECT_EQ(t.numFaces(), 1280);
  EXPECT_EQ(t.numEdges(), 1920);
  for (int e = 0; e < t.numEdges(); ++e) EXPECT_FALSE(t.isBoundaryEdge(e));
}

}  // namespace
}  // namespace pssm
