#include "pssm/Analyze/Render.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "pssm/Analyze/ReconstructionWarp.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

Eigen::Vector3d divergingColour(double t) {
  // Piecewise-linear approximation of Moreland's cool-warm map through white at 0.
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, -1.0, 1.0);
  const Eigen::Vector3d blue(0.23, 0.30, 0.75), red(0.71, 0.02, 0.15), mid(0.97, 0.97, 0.97);
  const Eigen::Vector3d lightBlue(0.55, 0.69, 0.99), lightRed(0.96, 0.60, 0.48);
  const double a = std::abs(t);
  const Eigen::Vector3d& inner = t < 0 ? lightBlue : lightRed;
  const Eigen::Vector3d& outer = t < 0 ? blue : red;
  return a < 0.5 ? Eigen::Vector3d(mid + (inner - mid) * (a / 0.5)) : Eigen::Vector3d(inner + (outer - inner) * ((a - 0.5) / 0.5));
}

static RenderView viewFromAxes(const std::string& name, const Eigen::Vector3d& right, const Eigen::Vector3d& up) {
  RenderView v;
  v.name = name;
  const Eigen::Vector3d z = right.cross(up).normalized();
  v.rotation.row(0) = right.normalized().transpose();
  v.rotation.row(1) = z.cross(right.normalized()).transpose();
  v.rotation.row(2) = z.transpose();
  return v;
}

std::vector<RenderView> principalViews(const TriangleMesh& mesh) {
  if (mesh.numVertices() == 0) throw InvalidArgument("principalViews: empty mesh");
  const Eigen::RowVector3d c = mesh.V.colwise().mean();
  const Eigen::MatrixXd x = mesh.V.rowwise() - c;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Eigen::Matrix3d(x.transpose() * x));
  Eigen::Matrix3d axes = es.eigenvectors();  // columns, ascending eigenvalue
  for (int k = 0; k < 3; ++k) {              // deterministic sign: largest |component| positive
    Eigen::Index i;
    axes.col(k).cwiseAbs().maxCoeff(&i);
    if (axes(i, k) < 0) axes.col(k) = -axes.col(k);
  }
  const Eigen::Vector3d small = axes.col(0), middle = axes.col(1), large = axes.col(2);
  return {viewFromAxes("front", large, middle), viewFromAxes("side", large, small),
          viewFromAxes("top", middle, small)};
}

RenderFraming framingFor(const std::vector<const TriangleMesh*>& meshes) {
  if (meshes.empty() || !meshes.front() || meshes.front()->numVertices() == 0)
    throw InvalidArgument("framingFor: no mesh");
  RenderFraming f;
  f.center = meshes.front()->V.colwise().mean().transpose();
  double r = 0.0;
  for (const TriangleMesh* m : meshes)
    if (m && m->numVertices() > 0) r = std::max(r, (m->V.rowwise() - f.center.transpose()).rowwise().norm().maxCoeff());
  f.halfExtent = r > 0 ? r : 1.0;
  return f;
}

namespace {
struct Sample {
  float depth = -std::numeric_limits<float>::infinity();
  float r = 0, g = 0, b = 0;
};
}  // namespace

RenderedImage renderMesh(const TriangleMesh& mesh, const Eigen::VectorXd& values, const ColourRange& range,
                         const RenderView& view, const RenderFraming& framing, const RenderOptions& opt) {
  if (opt.width < 1 || opt.height < 1 || opt.supersample < 1 || opt.width * opt.supersample > 16384 ||
      opt.height * opt.supersample > 16384)
    throw InvalidArgument("renderMesh: bad image size");
  if (values.size() != 0 && values.size() != mesh.numVertices())
    throw InvalidArgument("renderMesh: " + std::to_string(values.size()) + " values for " +
                          std::to_string(mesh.numVertices()) + " vertices");
  if (!(framing.halfExtent > 0)) throw InvalidArgument("renderMesh: framing half extent must be > 0");
  const int ss = opt.supersample, W = opt.width * ss, H = opt.height * ss;
  const double scale = 0.5 * std::min(W, H) * (1.0 - opt.margin) / framing.halfExtent;
  const PointMatrix normals = vertexNormals(mesh);
  const Eigen::Vector3d light = opt.light.normalized();
  const double span = range.hi - range.lo, mid = 0.5 * (range.hi + range.lo);
  const bool coloured = values.size() > 0;

  // Project all vertices once: pixel x, pixel y, depth (towards the viewer is larger).
  Eigen::MatrixXd proj(mesh.numVertices(), 3);
  Eigen::MatrixXd camNormals(mesh.numVertices(), 3);
  for (int i = 0; i < mesh.numVertices(); ++i) {
    const Eigen::Vector3d q = view.rotation * (mesh.V.row(i).transpose() - framing.center);
    proj.row(i) << 0.5 * W + q.x() * scale, 0.5 * H - q.y() * scale, q.z();
    camNormals.row(i) = (view.rotation * normals.row(i).transpose()).transpose();
  }
  std::vector<Sample> buf(size_t(W) * H);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const int ia = mesh.F(f, 0), ib = mesh.F(f, 1), ic = mesh.F(f, 2);
    const Eigen::Vector3d a = proj.row(ia), b = proj.row(ib), c = proj.row(ic);
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(W - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(H - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y) {
      const double py = y + 0.5;
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5;
        const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
        const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double depth = w0 * a.z() + w1 * b.z() + w2 * c.z();
        Sample& s = buf[size_t(y) * W + x];
        if (depth <= s.depth) continue;
        s.depth = float(depth);
        Eigen::Vector3d n = w0 * camNormals.row(ia) + w1 * camNormals.row(ib) + w2 * camNormals.row(ic);
        const double len = n.norm();
        const double lambert = len > 0 ? std::abs(n.dot(light)) / len : 1.0;
        const double shade = opt.ambient + (1.0 - opt.ambient) * lambert;
        Eigen::Vector3d base = opt.surfaceColour;
        if (coloured) {
          const double v = w0 * values(ia) + w1 * values(ib) + w2 * values(ic);
          base = divergingColour(span > 0 ? 2.0 * (v - mid) / span : 0.0);
        }
        s.r = float(base.x() * shade);
        s.g = float(base.y() * shade);
        s.b = float(base.z() * shade);
      }
    }
  }
  RenderedImage img;
  img.width = opt.width;
  img.height = opt.height;
  img.rgb.resize(size_t(opt.width) * opt.height * 3);
  long covered = 0;
  for (int y = 0; y < opt.height; ++y)
    for (int x = 0; x < opt.width; ++x) {
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const Sample& s = buf[size_t(y * ss + sy) * W + (x * ss + sx)];
          if (std::isfinite(s.depth)) {
            acc += Eigen::Vector3d(s.r, s.g, s.b);
            ++covered;
          } else {
            acc += opt.background;
          }
        }
      acc /= double(ss * ss);
      for (int k = 0; k < 3; ++k)
        img.rgb[(size_t(y) * opt.width + x) * 3 + k] = std::uint8_t(std::lround(std::clamp(acc(k), 0.0, 1.0) * 255.0));
    }
  img.coveredPixels = double(covered) / double(ss * ss);
  return img;
}

void writePng(const std::string& path, const RenderedImage& image) {
  if (image.width < 1 || image.height < 1 || image.rgb.size() != size_t(image.width) * image.height * 3)
    throw InvalidArgument(path + ": image has inconsistent size");
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(data->GetScalarPointer());
  for (int y = 0; y < image.height; ++y)  // VTK's image origin is the bottom-left corner
    std::copy_n(&image.rgb[size_t(image.height - 1 - y) * image.width * 3], size_t(image.width) * 3,
                dst + size_t(y) * image.width * 3);
  writeViaTemporary(path, [&](const std::string& tmp) {
    vtkNew<vtkPNGWriter> w;
    w->SetFileName(tmp.c_str());
    w->SetInputData(data);
    w->Write();
    if (w->GetErrorCode() != 0) throw IOError(path + ": cannot write PNG");
  });
}

}  // namespace pssm
