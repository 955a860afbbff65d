#pragma once
// Geodesic distance between arbitrary surface points from a GeodesicTable of vertex pairs.
//
// TwoLayerBarycentric (dissertation Chapter 5): D(x, y) = sum_i a_i sum_j b_j d(v_i, w_j), with
// x = sum a_i v_i in face (v_0, v_1, v_2) and y = sum b_j w_j in face (w_0, w_1, w_2). It always
// overestimates near the source (distance is cone-like there): about 0.15 (h/d)^2 relative.
//
// Trilateration (virtual source): in the plane of y's face, the point S with |S - w_j| = d(v_i, w_j)
// (the linear system of the circle differences) stands in for v_i, so d(v_i, y) = |S - y|; the
// same again in x's face with the three d(v_i, y). Exact when the distances are those of a point
// source on a developable patch; 10-1000x more accurate than two layers at short range.
//
// Both give 0 for identical points, the Euclidean distance inside one face, and +infinity when
// any of the nine vertex pairs is not in the table (beyond d_max).
#include "pssm/Common/TriangleMesh.h"
#include "pssm/Mesh/GeodesicTable.h"
#include "pssm/Mesh/SurfacePoint.h"

namespace pssm {

enum class PointDistanceScheme { TwoLayerBarycentric, Trilateration };

class SurfaceDistance {
public:
  /// Keeps references to both (they must outlive this object); the table must be of this mesh.
  SurfaceDistance(const TriangleMesh& mesh, const GeodesicTable& table);
  double operator()(const SurfacePoint& x, const SurfacePoint& y,
                    PointDistanceScheme scheme = PointDistanceScheme::Trilateration) const;

private:
  const TriangleMesh& mesh_;
  const GeodesicTable& table_;
};

}  // namespace pssm
