#include "pssm/Groom/Surface.h"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkIterativeClosestPointTransform.h>
#include <vtkLandmarkTransform.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkDecimatePro.h>
#include <vtkQuadricDecimation.h>
#include <vtkStaticPointLocator.h>
#include <vtkTriangleFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <Eigen/Geometry>

#include <cmath>

#include "PolyDataFilters.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/VtkMesh.h"

namespace pssm::groom {

double enclosedVolume(const TriangleMesh& m) {
  double v = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vector3 a = m.V.row(m.F(f, 0)).transpose(), b = m.V.row(m.F(f, 1)).transpose(),
                  c = m.V.row(m.F(f, 2)).transpose();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TriangleMesh extractSurface(const FloatImage3* image, double isovalue) {
  const auto region = image->GetLargestPossibleRegion();
  vtkNew<vtkImageData> vi;  // index space: spacing 1, origin 0; mapped to physical below
  vi->SetDimensions(int(region.GetSize(0)), int(region.GetSize(1)), int(region.GetSize(2)));
  vtkNew<vtkFloatArray> scalars;
  const vtkIdType n = vtkIdType(region.GetNumberOfPixels());
  scalars->SetNumberOfValues(n);
  const float* buf = image->GetBufferPointer();
  for (vtkIdType i = 0; i < n; ++i) scalars->SetValue(i, buf[i]);
  vi->GetPointData()->SetScalars(scalars);
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(vi);
  fe->SetValue(0, isovalue);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  fe->Update();
  TriangleMesh m = fromVtkPolyData(fe->GetOutput(), /*withPointData=*/false);
  if (m.numFaces() == 0) throw InvalidArgument("the image has no surface at isovalue " + std::to_string(isovalue));
  const auto origin = image->GetOrigin();
  const auto sp = image->GetSpacing();
  const auto dir = image->GetDirection();
  for (int i = 0; i < m.numVertices(); ++i) {
    double p[3];
    for (unsigned r = 0; r < 3; ++r) {
      p[r] = origin[r];
      for (unsigned c = 0; c < 3; ++c) p[r] += dir(r, c) * sp[c] * (m.V(i, c) + double(region.GetIndex(c)));
    }
    m.V.row(i) << p[0], p[1], p[2];
  }
  if (enclosedVolume(m) < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

vtkSmartPointer<vtkPolyData> windowedSincSmoothing(vtkPolyData* input, int iterations, double passband) {
  vtkNew<vtkWindowedSincPolyDataFilter> f;
  f->SetInputData(input);
  f->SetNumberOfIterations(iterations);
  f->SetPassBand(passband);
  f->NormalizeCoordinatesOn();
  f->BoundarySmoothingOff();
  f->FeatureEdgeSmoothingOff();
  f->NonManifoldSmoothingOn();
  f->Update();
  vtkSmartPointer<vtkPolyData> out = f->GetOutput();
  return out;
}

TriangleMesh smoothSurface(const TriangleMesh& mesh, int iterations, double passband) {
  if (iterations <= 0) return mesh;
  return fromVtkPolyData(windowedSincSmoothing(toVtkPolyData(mesh), iterations, passband), /*withPointData=*/false);
}

namespace {
// Run a VTK decimation filter (configured by `configure`) to about targetVertices; outward faces.
template <class Filter, class Configure>
TriangleMesh decimateWith(const TriangleMesh& mesh, int targetVertices, Configure&& configure) {
  if (targetVertices <= 0 || mesh.numVertices() <= targetVertices) return mesh;
  vtkNew<Filter> f;
  f->SetInputData(toVtkPolyData(mesh));
  f->SetTargetReduction(1.0 - double(targetVertices) / double(mesh.numVertices()));
  configure(f.GetPointer());
  f->Update();
  TriangleMesh out = fromVtkPolyData(f->GetOutput(), /*withPointData=*/false);
  if (enclosedVolume(out) < 0) out.F.col(1).swap(out.F.col(2));
  return out;
}
}  // namespace

TriangleMesh decimateSurface(const TriangleMesh& mesh, int targetVertices) {
  return decimateWith<vtkQuadricDecimation>(mesh, targetVertices, [](vtkQuadricDecimation* f) { f->VolumePreservationOn(); });
}

TriangleMesh decimateSurfaceKeepingTopology(const TriangleMesh& mesh, int targetVertices) {
  return decimateWith<vtkDecimatePro>(mesh, targetVertices, [](vtkDecimatePro* f) {
    f->PreserveTopologyOn();
    f->SplittingOff();
    f->BoundaryVertexDeletionOff();
  });
}

Matrix4 icpTransform(const TriangleMesh& source, const TriangleMesh& target, bool similarity, int iterations,
                     int landmarks) {
  vtkNew<vtkIterativeClosestPointTransform> icp;
  auto src = toVtkPolyData(source), tgt = toVtkPolyData(target);
  icp->SetSource(src);
  icp->SetTarget(tgt);
  if (similarity) icp->GetLandmarkTransform()->SetModeToSimilarity();
  else icp->GetLandmarkTransform()->SetModeToRigidBody();
  icp->SetMaximumNumberOfIterations(iterations);
  icp->SetMaximumNumberOfLandmarks(landmarks);
  icp->StartByMatchingCentroidsOn();
  icp->CheckMeanDistanceOn();
  icp->SetMaximumMeanDistance(1e-6);
  icp->Modified();
  icp->Update();
  Matrix4 M;
  vtkMatrix4x4* vm = icp->GetMatrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = vm->GetElement(r, c);
  return M;
}

static double meanClosest(const TriangleMesh& a, const Vector3& ca, const TriangleMesh& b, const Vector3& cb) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (int i = 0; i < b.numVertices(); ++i) pts->InsertNextPoint(b.V(i, 0) - cb[0], b.V(i, 1) - cb[1], b.V(i, 2) - cb[2]);
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  vtkNew<vtkStaticPointLocator> loc;
  loc->SetDataSet(pd);
  loc->BuildLocator();
  double sum = 0;
  for (int i = 0; i < a.numVertices(); ++i) {
    const double p[3] = {a.V(i, 0) - ca[0], a.V(i, 1) - ca[1], a.V(i, 2) - ca[2]};
    double q[3];
    pts->GetPoint(loc->FindClosestPoint(p), q);
    sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
  }
  return a.numVertices() ? sum / a.numVertices() : 0.0;
}

double centredChamferDistance(const TriangleMesh& a, const TriangleMesh& b) {
  const Vector3 ca = a.V.colwise().mean().transpose(), cb = b.V.colwise().mean().transpose();
  return 0.5 * (meanClosest(a, ca, b, cb) + meanClosest(b, cb, a, ca));
}

}  // namespace pssm::groom
