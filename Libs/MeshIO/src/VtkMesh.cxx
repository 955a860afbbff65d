#include "pssm/IO/VtkMesh.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

TriangleMesh fromVtkPolyData(vtkPolyData* pdIn, bool withPointData) {
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(pdIn);
  tri->PassVertsOff();
  tri->PassLinesOff();
  tri->Update();
  vtkPolyData* pd = tri->GetOutput();
  TriangleMesh m;
  const vtkIdType n = pd->GetNumberOfPoints();
  m.V.resize(n, 3);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    pd->GetPoint(i, p);
    for (int d = 0; d < 3; ++d) m.V(i, d) = p[d];
  }
  vtkCellArray* polys = pd->GetPolys();
  m.F.resize(polys->GetNumberOfCells(), 3);
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  for (vtkIdType c = 0; polys->GetNextCell(ids); ++c)
    for (int d = 0; d < 3; ++d) m.F(c, d) = static_cast<int>(ids->GetId(d));
  vtkPointData* pdat = pd->GetPointData();
  for (int a = 0; withPointData && a < pdat->GetNumberOfArrays(); ++a) {
    vtkDataArray* arr = pdat->GetArray(a);
    if (!arr || !arr->GetName() || arr->GetNumberOfTuples() != n) continue;
    Eigen::MatrixXd values(n, arr->GetNumberOfComponents());
    for (vtkIdType i = 0; i < n; ++i)
      for (int c = 0; c < arr->GetNumberOfComponents(); ++c) values(i, c) = arr->GetComponent(i, c);
    m.pointData[arr->GetName()] = values;
  }
  return m;
}

vtkSmartPointer<vtkPolyData> toVtkPolyData(const TriangleMesh& m) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i) pts->SetPoint(i, m.V(i, 0), m.V(i, 1), m.V(i, 2));
  vtkNew<vtkCellArray> polys;
  for (int f = 0; f < m.numFaces(); ++f) {
    vtkIdType ids[3] = {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
    polys->InsertNextCell(3, ids);
  }
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  for (const auto& [name, values] : m.pointData) {
    if (values.rows() != m.numVertices())
      throw InvalidArgument("point-data array '" + name + "' has " + std::to_string(values.rows()) +
                            " rows, mesh has " + std::to_string(m.numVertices()) + " vertices");
    vtkNew<vtkDoubleArray> arr;
    arr->SetName(name.c_str());
    arr->SetNumberOfComponents(static_cast<int>(values.cols()));
    arr->SetNumberOfTuples(values.rows());
    for (Eigen::Index i = 0; i < values.rows(); ++i)
      for (Eigen::Index c = 0; c < values.cols(); ++c) arr->SetComponent(i, int(c), values(i, c));
    pd->GetPointData()->AddArray(arr);
  }
  return pd;
}

}  // namespace pssm
