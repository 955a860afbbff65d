#include "pssm/Analyze/Reconstruction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "pssm/Analyze/ReconstructionNames.h"
#include "pssm/Analyze/ReconstructionWarp.h"
#include "pssm/Analyze/TimeTrend.h"
#include "pssm/IO/Parameters.h"
#include <Eigen/Geometry>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"

namespace fs = std::filesystem;

namespace pssm {

TriangleMesh icosphereMesh(int level) {
  if (level < 0 || level > 7) throw InvalidArgument("icosphereMesh: level must be in 0..7");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoints;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      midpoints.emplace(key, int(v.size()) - 1);
      return int(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const int a = mid(tri[0], tri[1]), b = mid(tri[1], tri[2]), c = mid(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f.swap(next);
  }
  TriangleMesh m;
  m.V.resize(Eigen::Index(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(Eigen::Index(i)) = v[i].transpose();
  m.F.resize(Eigen::Index(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i)
    for (int k = 0; k < 3; ++k) m.F(Eigen::Index(i), k) = f[i][k];
  return m;
}

int closestSubjectToMean(const AnalysisResults& r) {
  int best = -1;
  double bestD = std::numeric_limits<double>::infinity();
  for (Eigen::Index n = 0; n < r.shapes.cols(); ++n) {
    const double d = (r.shapes.col(n) - r.mean).squaredNorm();
    if (d < bestD) {
      bestD = d;
      best = int(n);
    }
  }
  return best;
}

namespace {

/// One domain's template surface and the warp from its template particles.
struct DomainWarp {
  TriangleMesh surface;
  PointMatrix source;  // template particles of this domain
  int offset = 0;      // first particle of the domain in the whole shape
  std::unique_ptr<ThinPlateSpline3> tps;
};

PointMatrix domainRows(const PointMatrix& all, int offset, int count) {
  return all.middleRows(offset, count);
}

class ShapeWarper {
public:
  std::vector<DomainWarp> domains;

  /// The thin-plate interpolant of a per-particle vector field, at the template vertices
  /// (linear in the field, so field(target) is the warped template).
  PointMatrix field(const PointMatrix& values) const {
    PointMatrix out(numVertices(), 3);
    Eigen::Index row = 0;
    for (const DomainWarp& d : domains) {
      const PointMatrix part = domainRows(values, d.offset, int(d.source.rows()));
      out.middleRows(row, d.surface.numVertices()) = d.tps->warp(part, d.surface.V);
      row += d.surface.numVertices();
    }
    return out;
  }

  TriangleMesh mesh(const PointMatrix& points) const {
    TriangleMesh m;
    m.V = field(points);
    m.F.resize(numFaces(), 3);
    Eigen::Index frow = 0, voff = 0;
    for (const DomainWarp& d : domains) {
      m.F.middleRows(frow, d.surface.numFaces()) = d.surface.F.array() + int(voff);
      frow += d.surface.numFaces();
      voff += d.surface.numVertices();
    }
    return m;
  }

  Eigen::Index numVertices() const {
    Eigen::Index n = 0;
    for (const auto& d : domains) n += d.surface.numVertices();
    return n;
  }
  Eigen::Index numFaces() const {
    Eigen::Index n = 0;
    for (const auto& d : domains) n += d.surface.numFaces();
    return n;
  }
};

/// Median over `points` of the distance to the nearest vertex of `m`.
double medianDistanceToVertices(const PointMatrix& points, const TriangleMesh& m) {
  std::vector<double> d(size_t(points.rows()));
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    d[size_t(i)] = (m.V.rowwise() - points.row(i)).rowwise().squaredNorm().minCoeff();
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d.empty() ? 0.0 : std::sqrt(d[d.size() / 2]);
}

double medianEdgeLength(const TriangleMesh& m) {
  std::vector<double> e;
  e.reserve(size_t(m.numFaces()));
  for (int f = 0; f < m.numFaces(); ++f) e.push_back((m.V.row(m.F(f, 0)) - m.V.row(m.F(f, 1))).norm());
  if (e.empty()) return 0.0;
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

/// Whether `points` lie on `m`: median nearest-vertex distance within twice the larger of the
/// particle spacing and the mesh's median edge length. Reports both numbers.
bool onSurface(const PointMatrix& points, const TriangleMesh& m, double& off, double& tol) {
  off = medianDistanceToVertices(points, m);
  tol = 2.0 * std::max(medianNearestNeighbourDistance(points), medianEdgeLength(m));
  return off <= tol;
}

/// "<dir>/<stem>_local.particles" beside subject file `index` when its name ends in
/// "_world.particles" and the sibling exists; "" otherwise.
std::string localParticleSibling(const AnalysisResults& r, size_t index) {
  if (index >= r.subjectFiles.size()) return "";
  const std::string& f = r.subjectFiles[index];
  const std::string tag = "_world.particles";
  if (f.size() < tag.size() || f.compare(f.size() - tag.size(), tag.size(), tag) != 0) return "";
  const std::string local = f.substr(0, f.size() - tag.size()) + "_local.particles";
  std::error_code ec;
  return fs::is_regular_file(local, ec) ? local : "";
}

/// Largest |r_j - r_k| / (R * angle_jk) over each particle and its angular nearest neighbour
/// (r: distance to the centroid, R: mean r).
double radialSlope(const PointMatrix& p) {
  const Eigen::RowVector3d c = p.colwise().mean();
  const Eigen::VectorXd r = (p.rowwise() - c).rowwise().norm();
  const double R = r.mean();
  double worst = 0.0;
  for (Eigen::Index j = 0; j < p.rows(); ++j) {
    double bestAngle = std::numeric_limits<double>::infinity();
    Eigen::Index k = -1;
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      if (i == j) continue;
      const double cosA = std::clamp((p.row(j) - c).dot(p.row(i) - c) / (r(j) * r(i)), -1.0, 1.0);
      const double a = std::acos(cosA);
      if (a < bestAngle) {
        bestAngle = a;
        k = i;
      }
    }
    if (k < 0) continue;
    const double dr = std::abs(r(j) - r(k));
    worst = std::max(worst, bestAngle > 0 ? dr / (R * bestAngle) : (dr > 0 ? std::numeric_limits<double>::infinity() : 0.0));
  }
  return worst;
}

std::vector<int> domainOffsets(const AnalysisResults& r) {
  std::vector<int> offsets;
  int off = 0;
  std::vector<int> counts = r.particlesPerDomain;
  if (counts.empty()) counts.push_back(r.particles);
  for (int c : counts) {
    offsets.push_back(off);
    off += c;
  }
  if (off != r.particles) throw InvalidArgument("particlesPerDomain does not sum to the particle count");
  offsets.push_back(off);
  return offsets;
}

}  // namespace

struct SurfaceReconstructor::Impl {
  ShapeWarper warper;
  const AnalysisResults* results = nullptr;
  bool available = false;
  std::string note;
  int templateSubject = -1;
  double lambda = 0.0;
};

SurfaceReconstructor::~SurfaceReconstructor() = default;
bool SurfaceReconstructor::available() const { return impl_->available; }
const std::string& SurfaceReconstructor::note() const { return impl_->note; }
int SurfaceReconstructor::templateSubject() const { return impl_->templateSubject; }
double SurfaceReconstructor::lambda() const { return impl_->lambda; }

TriangleMesh SurfaceReconstructor::shape(const Vector& x) const {
  if (!impl_->available) throw InvalidArgument("no surfaces: " + impl_->note);
  if (x.size() != impl_->results->mean.size())
    throw InvalidArgument("shape vector has length " + std::to_string(x.size()) + ", expected " +
                          std::to_string(impl_->results->mean.size()));
  return impl_->warper.mesh(impl_->results->toPoints(x));
}

PointMatrix SurfaceReconstructor::field(const PointMatrix& f) const {
  if (!impl_->available) throw InvalidArgument("no surfaces: " + impl_->note);
  if (f.rows() != impl_->results->particles || f.cols() != 3)
    throw InvalidArgument("per-particle field must be particles x 3");
  return impl_->warper.field(f);
}

SurfaceReconstructor::SurfaceReconstructor(const AnalysisResults& r, const ReconstructionOptions& opt)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.results = &r;
  if (r.dims != 3) {
    I.note = "surfaces are reconstructed for 3D particles only (these are " + std::to_string(r.dims) + "D)";
    return;
  }
  if (r.mean.size() != Eigen::Index(r.dims) * r.particles || r.shapes.rows() != r.mean.size())
    throw InvalidArgument("reconstruction: mean/shapes do not match dims * particles");
  if (!(opt.regularization >= 0)) throw InvalidArgument("reconstruction regularization must be >= 0");
  const std::vector<int> offsets = domainOffsets(r);
  const int domains = int(offsets.size()) - 1;
  const PointMatrix meanPoints = r.toPoints(r.mean);
  ShapeWarper& warper = I.warper;
  warper.domains.resize(domains);
  const bool fromSphere = r.templateMesh.empty() && r.meshFiles.empty();
  if (!r.templateMesh.empty()) {
    if (domains != 1) throw InvalidArgument("a template mesh is supported for single-domain shapes only");
    warper.domains[0].surface = readMesh(r.templateMesh);
    warper.domains[0].source = meanPoints;
    I.note = "template surface " + r.templateMesh + " (taken to lie in the space of the mean shape)";
  } else if (!r.meshFiles.empty()) {
    const int n = int(r.shapes.cols());
    if (int(r.meshFiles.size()) != n * domains)
      throw InvalidArgument(std::to_string(r.meshFiles.size()) + " mesh files for " + std::to_string(n) +
                            " subjects with " + std::to_string(domains) + " domains each");
    const int s = opt.templateSubject >= 0 ? opt.templateSubject : closestSubjectToMean(r);
    if (s < 0 || s >= n) throw InvalidArgument("template subject " + std::to_string(s) + " out of range");
    const PointMatrix subj = r.toPoints(r.shapes.col(s));
    for (int d = 0; d < domains; ++d) {
      warper.domains[d].surface = readMesh(r.meshFiles[size_t(s) * domains + d]);
      warper.domains[d].source = domainRows(subj, offsets[d], offsets[d + 1] - offsets[d]);
    }
    I.templateSubject = s;
    const std::string name = size_t(s) < r.subjectNames.size() ? r.subjectNames[s] : std::to_string(s);
    I.note = "template: mesh of subject " + name + (opt.templateSubject >= 0 ? " (chosen)" : " (closest to the mean)");
    for (int d = 0; d < domains; ++d) {  // the particles must lie on their mesh (same coordinate frame)
      DomainWarp& w = warper.domains[d];
      const std::string meshFile = r.meshFiles[size_t(s) * domains + d];
      double off = 0.0, tol = 0.0;
      const bool worldOn = onSurface(w.source, w.surface, off, tol);
      // Groomed meshes are in the groomed (local) frame, world particles after Procrustes: the
      // optimizer's sibling "<stem>_local.particles" lies on that mesh, and the spline (affine part
      // included) then carries the mesh into the world frame of the shapes. Used whenever it exists
      // and fits the mesh better than the world particles.
      const std::string local = localParticleSibling(r, size_t(s) * domains + d);
      bool usedLocal = false;
      if (!local.empty()) {
        const PointMatrix lp = readParticles(local, 3);
        double offLocal = 0.0, tolLocal = 0.0;
        if (lp.rows() == w.source.rows() && onSurface(lp, w.surface, offLocal, tolLocal) &&
            (!worldOn || offLocal < off)) {
          w.source = lp;
          usedLocal = true;
          I.note += "; its local particles " + fs::path(local).filename().string() +
                    " map the mesh into the frame of the world particles";
        }
      }
      if (!worldOn && !usedLocal) {
        std::ostringstream msg;
        msg << "the particles of subject " << name << " lie a median " << off << " away from its mesh " << meshFile
            << " (tolerance " << tol << ") and no matching _local.particles file lies on it: mesh and particles are "
            << "in different coordinate frames: no surfaces";
        I.note = msg.str();
        warper.domains.clear();
        return;
      }
    }
  } else {
    const TriangleMesh sphere = icosphereMesh(opt.sphereSubdivisions);
    for (int d = 0; d < domains; ++d) {
      const PointMatrix p = domainRows(meanPoints, offsets[d], offsets[d + 1] - offsets[d]);
      const Eigen::RowVector3d c = p.colwise().mean();
      const Eigen::VectorXd radius = (p.rowwise() - c).rowwise().norm();
      if (radius.minCoeff() <= 1e-9 * std::max(1.0, radius.maxCoeff())) {
        I.note = "no meshes given and a particle coincides with its domain centroid: no surfaces";
        return;
      }
      const double R = radius.mean();
      DomainWarp& w = warper.domains[d];
      w.source = ((p.rowwise() - c).array().colwise() / radius.array() * R).matrix().rowwise() + c;
      w.surface = sphere;
      w.surface.V = (sphere.V * R).rowwise() + c;
    }
    I.note = "no meshes given: template is an icosphere mapped onto the mean particles (valid for shapes "
             "star-shaped about their centroid)";
  }
  // Warps, regularisation relative to each domain's particle spacing.
  for (int d = 0; d < domains; ++d) {
    DomainWarp& w = warper.domains[d];
    w.offset = offsets[d];
    const double lambda = opt.regularization * medianNearestNeighbourDistance(w.source);
    I.lambda = std::max(I.lambda, lambda);
    w.tps = std::make_unique<ThinPlateSpline3>(w.source, lambda);
  }
  if (fromSphere) {
    // Refuse folded sphere maps: the warp's Jacobian must keep its orientation on the template.
    for (int d = 0; d < domains; ++d) {
      const DomainWarp& w = warper.domains[d];
      const Eigen::MatrixXd coef = w.tps->solve(domainRows(meanPoints, offsets[d], offsets[d + 1] - offsets[d]));
      int folded = 0;
      for (int v = 0; v < w.surface.numVertices(); ++v)
        if (w.tps->jacobian(coef, w.surface.V.row(v).transpose()).determinant() <= 0) ++folded;
      const double fraction = double(folded) / std::max(1, w.surface.numVertices());
      // Particles in the same direction from the centroid meet at one sphere point: the smooth
      // warp cannot pass through both, which shows as a residual at the particles.
      const PointMatrix target = domainRows(meanPoints, offsets[d], offsets[d + 1] - offsets[d]);
      const double residual = (w.tps->apply(coef, w.source) - target).rowwise().norm().maxCoeff();
      const double spacing = medianNearestNeighbourDistance(target);
      // A ray from the centroid must cross the surface once: neighbours in direction must be
      // neighbours in radius too (slope |dr| / (R dtheta) of at most 5, i.e. the surface is
      // within ~79 degrees of facing the centroid).
      const double slope = radialSlope(target);
      if (fraction > 0.002 || residual > 0.5 * spacing || slope > 5.0) {
        std::ostringstream s;
        s << "no meshes given and the shape is not star-shaped about its centroid, so the icosphere template "
             "cannot be mapped onto it (folded template vertices "
          << 100.0 * fraction << "%, largest particle residual " << residual << " (spacing " << spacing
          << "), radial slope " << slope << "): no surfaces";
        I.note = s.str();
        warper.domains.clear();
        return;
      }
    }
  }
  I.available = true;
}

ReconstructedSurfaces reconstructSurfaces(const AnalysisResults& r, const ReconstructionOptions& opt) {
  ReconstructedSurfaces out;
  const SurfaceReconstructor rec(r, opt);
  out.note = rec.note();
  if (!rec.available()) return out;
  out.templateSubject = rec.templateSubject();
  out.lambda = rec.lambda();
  const PointMatrix meanPoints = r.toPoints(r.mean);
  out.mean = rec.shape(r.mean);
  const PointMatrix meanNormals = vertexNormals(out.mean);
  auto normalComponent = [&](const PointMatrix& field) {
    return Eigen::MatrixXd((field.array() * meanNormals.array()).rowwise().sum());
  };

  // Modes: per-sd displacement fields on the mean, and the sample surfaces.
  const int K = int(r.eigenvalues.size());
  const int nModes = std::min(K, std::max(0, opt.maxModes));
  std::vector<double> sigmas = r.modeSigmas;
  if (sigmas.empty()) sigmas = {-2.0, 2.0};
  for (int k = 0; k < nModes; ++k) {
    const double sd = std::sqrt(std::max(0.0, r.eigenvalues(k)));
    const PointMatrix disp = rec.field(r.toPoints(sd * r.modes.col(k)));
    out.mean.pointData[modeArrayName(k) + "_displacement"] = disp;
    out.mean.pointData[modeArrayName(k) + "_normal_displacement"] = normalComponent(disp);
    for (double s : sigmas) {
      ModeSurface ms;
      ms.mode = k;
      ms.sigma = s;
      ms.mesh = rec.shape(r.modeShape(k, s));
      const PointMatrix d = ms.mesh.V - out.mean.V;
      ms.mesh.pointData["displacement"] = d;
      ms.mesh.pointData["displacement_magnitude"] = d.rowwise().norm();
      ms.mesh.pointData["normal_displacement"] = normalComponent(d);
      out.modes.push_back(std::move(ms));
    }
  }

  // Groups: means from the shapes and labels.
  if (!r.groupLabels.empty()) {
    for (const std::string& g : r.groupNames) {
      Vector sum = Vector::Zero(r.mean.size());
      int count = 0;
      for (size_t n = 0; n < r.groupLabels.size(); ++n)
        if (r.groupLabels[n] == g) {
          sum += r.shapes.col(Eigen::Index(n));
          ++count;
        }
      if (count > 0) out.groups.push_back({g, rec.shape(sum / count)});
    }
  }
  for (const GroupComparison& c : r.groupComparisons) {
    const std::string p = comparisonArrayName(c);
    if (c.meanDifference.rows() == r.particles) {
      const PointMatrix diff = rec.field(c.meanDifference);
      out.mean.pointData[p + "_mean_difference"] = diff;
      out.mean.pointData[p + "_difference_magnitude"] = diff.rowwise().norm();
      out.mean.pointData[p + "_normal_displacement"] = normalComponent(diff);
    }
    if (c.ldaDisplacement.rows() == r.particles)
      out.mean.pointData[p + "_lda_direction"] = rec.field(c.ldaDisplacement);
    // Scalars stay in their range: normalised Gaussian weights, not the spline.
    if (c.particlePValues.size() == r.particles)
      out.mean.pointData[p + "_pvalue"] = interpolateParticleValues(meanPoints, c.particlePValues, out.mean.V);
    if (c.particlePValuesFdr.size() == r.particles)
      out.mean.pointData[p + "_pvalue_fdr"] = interpolateParticleValues(meanPoints, c.particlePValuesFdr, out.mean.V);
    if (c.particleT2.size() == r.particles)
      out.mean.pointData[p + "_t2"] = interpolateParticleValues(meanPoints, c.particleT2, out.mean.V);
  }
  // Time trend: the line / population trend at min, mean, max t; each subject's trend over its own t range.
  const TimeTrendResult& tt = r.timeTrend;
  if (tt.available) {
    auto trendSurface = [&](const std::string& label, int subject, double t) {
      TrendSurface ts;
      ts.label = label;
      ts.subject = subject;
      ts.t = t;
      ts.mesh = rec.shape(trendShape(r, t, subject));
      const PointMatrix d = ts.mesh.V - out.mean.V;
      ts.mesh.pointData["displacement"] = d;
      ts.mesh.pointData["normal_displacement"] = normalComponent(d);
      out.trend.push_back(std::move(ts));
    };
    const double lo = tt.t.minCoeff(), hi = tt.t.maxCoeff(), mid = tt.t.mean();
    trendSurface(tt.variable + " = " + formatDouble(lo) + " (smallest)", -1, lo);
    trendSurface(tt.variable + " = " + formatDouble(mid) + " (mean)", -1, mid);
    trendSurface(tt.variable + " = " + formatDouble(hi) + " (largest)", -1, hi);
    if (tt.mixedEffects) {
      const int m = std::min(int(tt.subjects.size()), std::max(0, opt.maxTrendSubjects));
      for (int i = 0; i < m; ++i) {
        double a = INFINITY, b = -INFINITY;
        for (std::size_t n = 0; n < tt.subjectOfShape.size(); ++n)
          if (tt.subjectOfShape[n] == i) {
            a = std::min(a, tt.t(Eigen::Index(n)));
            b = std::max(b, tt.t(Eigen::Index(n)));
          }
        const std::string who = "subject " + tt.subjects[std::size_t(i)] + ", " + tt.variable + " = ";
        trendSurface(who + formatDouble(a), i, a);
        if (b > a) trendSurface(who + formatDouble(b), i, b);
      }
    }
  }
  for (const auto& [name, values] : out.mean.pointData)
    if (!values.allFinite()) throw NumericalError("reconstruction: non-finite values in array " + name);
  out.available = true;
  return out;
}

void writeReconstructedSurfaces(ReconstructedSurfaces& s, const std::string& outputDir, const ReconstructionOptions& opt) {
  if (!s.available) return;
  if (opt.meshExtension != ".vtk" && opt.meshExtension != ".vtp")
    throw InvalidArgument("reconstruction mesh extension must be .vtk or .vtp (they keep point data)");
  const fs::path dir = fs::path(outputDir) / "meshes";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IOError(dir.string() + ": cannot create directory: " + ec.message());
  auto put = [&](const std::string& name, const TriangleMesh& m) {
    writeMesh((dir / (name + opt.meshExtension)).string(), m);
    s.files.push_back("meshes/" + name + opt.meshExtension);
  };
  put("mean", s.mean);
  for (const ModeSurface& m : s.modes) put(modeSampleFileStem(m.mode, m.sigma), m.mesh);
  for (const GroupSurface& g : s.groups) put("group_" + safeName(g.group) + "_mean", g.mesh);
}

}  // namespace pssm
