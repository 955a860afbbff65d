#include "pssm/Generate/CohortWriter.h"

#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>
#include <itkImage.h>
#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Progress.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/Parameters.h"
#include "pssm/IO/ParticleFile.h"

namespace fs = std::filesystem;

namespace pssm::generate {

namespace {

template <unsigned D>
typename FloatImage<D>::Pointer toImage(const Grid& g, const std::vector<float>& values) {
  auto image = FloatImage<D>::New();
  typename FloatImage<D>::RegionType region;
  typename FloatImage<D>::SpacingType spacing;
  typename FloatImage<D>::PointType origin;
  for (unsigned a = 0; a < D; ++a) {
    region.SetSize(a, static_cast<itk::SizeValueType>(g.size[a]));
    spacing[a] = g.spacing[a];
    origin[a] = g.origin[a];
  }
  image->SetRegions(region);
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->Allocate();
  std::copy(values.begin(), values.end(), image->GetBufferPointer());
  return image;
}

double signedVolume(const TriangleMesh& m) {
  double v = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

std::string imageName(const ShapeRecord& r, const WriteOptions& o) { return r.name + o.imageExtension; }
std::string meshName(const ShapeRecord& r, const WriteOptions& o) { return r.name + o.meshExtension; }
std::string particleName(const ShapeRecord& r) { return r.name + ".particles"; }
bool wantsParticles(const Cohort& c, const WriteOptions& o) {
  return o.writeParticles && !c.shapes.empty() && c.shapes.front().points.rows() > 0;
}
bool wantsMeshes(const Cohort& c, const WriteOptions& o) { return o.writeMeshes && c.dimension == 3; }

std::string csvText(const Cohort& c, const WriteOptions& o) {
  std::string s = "name,group";
  if (c.longitudinal) s += ",subject,time";
  for (const auto& col : c.valueColumns) s += "," + col;
  s += ",segmentation";
  if (wantsMeshes(c, o)) s += ",mesh";
  if (wantsParticles(c, o)) s += c.pointsAreLandmarks ? ",landmarks" : ",particles";
  s += "\n";
  for (const auto& r : c.shapes) {
    s += r.name + "," + std::to_string(r.group);
    if (c.longitudinal) s += "," + std::to_string(r.subject) + "," + formatDouble(r.time);
    for (double v : r.values) s += "," + formatDouble(v);
    s += "," + imageName(r, o);
    if (wantsMeshes(c, o)) s += "," + meshName(r, o);
    if (wantsParticles(c, o)) s += "," + particleName(r);
    s += "\n";
  }
  return s;
}

std::string summaryText(const Cohort& c) {
  std::string s = "family " + std::string(familyName(c.family)) + "\nshapes " + std::to_string(c.shapes.size()) +
                  "\ndimension " + std::to_string(c.dimension) + "\n";
  std::string size, spacing, origin;
  for (int a = 0; a < c.dimension; ++a) {
    size += (a ? " " : "") + std::to_string(c.grid.size[a]);
    spacing += (a ? " " : "") + formatDouble(c.grid.spacing[a]);
    origin += (a ? " " : "") + formatDouble(c.grid.origin[a]);
  }
  s += "size " + size + "\nspacing " + spacing + "\norigin " + origin + "\n";
  for (const auto& kv : c.summary) s += kv.first + " " + kv.second + "\n";
  return s;
}

}  // namespace

TriangleMesh contourField(const Grid& g, const std::vector<float>& field, double isoValue) {
  if (g.dimension != 3) throw InvalidArgument("contourField: meshes are made from 3D grids only");
  vtkNew<vtkImageData> image;
  image->SetDimensions(g.size[0], g.size[1], g.size[2]);
  image->SetSpacing(g.spacing[0], g.spacing[1], g.spacing[2]);
  image->SetOrigin(g.origin[0], g.origin[1], g.origin[2]);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfValues(static_cast<vtkIdType>(field.size()));
  for (size_t i = 0; i < field.size(); ++i) scalars->SetValue(static_cast<vtkIdType>(i), field[i]);
  image->GetPointData()->SetScalars(scalars);
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, isoValue);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  vtkPolyData* poly = contour->GetOutput();
  TriangleMesh m;
  m.V.resize(poly->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    m.V.row(i) << p[0], p[1], p[2];
  }
  vtkCellArray* polys = poly->GetPolys();
  m.F.resize(polys->GetNumberOfCells(), 3);
  vtkNew<vtkIdList> ids;
  Eigen::Index f = 0;
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    if (ids->GetNumberOfIds() != 3) continue;
    for (int j = 0; j < 3; ++j) m.F(f, j) = static_cast<int>(ids->GetId(j));
    ++f;
  }
  m.F.conservativeResize(f, 3);
  if (m.numFaces() == 0) throw NumericalError("marching cubes produced no triangles");
  if (signedVolume(m) < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

std::vector<std::string> plannedOutputs(const Cohort& c, const WriteOptions& o) {
  std::vector<std::string> files;
  for (const auto& r : c.shapes) {
    files.push_back(imageName(r, o));
    if (wantsMeshes(c, o)) files.push_back(meshName(r, o));
    if (wantsParticles(c, o)) files.push_back(particleName(r));
  }
  files.push_back("cohort-summary.txt");
  if (!o.parametersXml.empty()) files.push_back("generate-params.xml");
  files.push_back("cohort.csv");
  return files;
}

void writeCohort(const Cohort& c, const WriteOptions& o) {
  const fs::path dir(o.outputDir.empty() ? "." : o.outputDir);
  const std::vector<std::string> files = plannedOutputs(c, o);
  if (!o.force)
    for (const auto& f : files) {
      std::error_code ec;
      if (fs::exists(dir / f, ec))
        throw IOError("output file '" + (dir / f).string() + "' exists; use --force to overwrite");
    }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IOError("cannot create output directory '" + dir.string() + "': " + ec.message());
  if (o.writeMeshes && c.dimension == 2) log::warning("meshes are written for 3D families only");
  Progress progress("generate", c.shapes.size());
  for (std::size_t k = 0; k < c.shapes.size(); ++k) {
    const ShapeRecord& r = c.shapes[k];
    const std::vector<float> seg = voxelize(c, k, o.supersample);
    const std::string imagePath = (dir / imageName(r, o)).string();
    if (c.dimension == 2) writeImage<2>(imagePath, toImage<2>(c.grid, seg).GetPointer());
    else writeImage<3>(imagePath, toImage<3>(c.grid, seg).GetPointer());
    if (wantsMeshes(c, o)) {
      const TriangleMesh mesh = o.meshFromSegmentation ? contourField(c.grid, seg, 0.5)
                                                       : contourField(c.grid, sampleImplicit(c, k), 0.0);
      writeMesh((dir / meshName(r, o)).string(), mesh);
    }
    if (wantsParticles(c, o)) writeParticles((dir / particleName(r)).string(), r.points);
    progress.increment(r.name);
  }
  progress.finish();
  const std::string summary = summaryText(c);
  writeFileAtomically((dir / "cohort-summary.txt").string(), [&](std::ostream& s) { s << summary; });
  if (!o.parametersXml.empty())
    writeFileAtomically((dir / "generate-params.xml").string(), [&](std::ostream& s) { s << o.parametersXml; });
  const std::string csv = csvText(c, o);
  writeFileAtomically((dir / "cohort.csv").string(), [&](std::ostream& s) { s << csv; });
  log::info("wrote " + std::to_string(c.shapes.size()) + " shapes to " + dir.string());
}

}  // namespace pssm::generate
