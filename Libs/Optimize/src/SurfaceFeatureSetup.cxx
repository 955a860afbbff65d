#include "SurfaceFeatureSetup.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "GeodesicSetup.h"
#include "SurfaceFeatures.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Mesh/LandmarkDistance.h"
#include "pssm/Mesh/LocatedSurface.h"
#include "pssm/Mesh/MeshFIM.h"
#include "pssm/Particles/GeodesicSurfaceDomain.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

namespace pssm::detail {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// One landmark file's points grouped by label (labels in first-appearance order).
struct LabelledLandmarks {
  std::string file;
  std::vector<std::string> labels;
  std::vector<std::vector<LandmarkRow>> rows;  // per label
  bool implicitLabels = false;                 // row indices (particle format without landmark_labels)
  int lastLine = 0;
};

LabelledLandmarks readGrouped(const std::string& file, const SurfaceFeatureSettings& f) {
  LabelledLandmarks g;
  g.file = file;
  const bool csv = [&] {
    std::string e = file.size() >= 4 ? file.substr(file.size() - 4) : "";
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e == ".csv";
  }();
  g.implicitLabels = !csv && f.landmarkLabels.empty();
  const std::vector<LandmarkRow> rows = readLandmarkFile(file, csv ? std::vector<std::string>{} : f.landmarkLabels);
  std::map<std::string, std::size_t> at;
  for (const LandmarkRow& r : rows) {
    auto [it, fresh] = at.emplace(r.label, g.labels.size());
    if (fresh) {
      g.labels.push_back(r.label);
      g.rows.emplace_back();
    }
    g.rows[it->second].push_back(r);
    g.lastLine = std::max(g.lastLine, r.line);
  }
  return g;
}

/// Reorders `g` to the labels of `ref` (same set, any order); issues otherwise.
void matchLabels(LabelledLandmarks& g, const LabelledLandmarks& ref, std::vector<ParseIssue>& issues) {
  if (g.implicitLabels && ref.implicitLabels) {
    if (g.labels.size() != ref.labels.size())
      issues.push_back({g.file, g.lastLine, "landmark_files",
                        std::to_string(g.labels.size()) + " landmarks but " + ref.file + " (the first shape's) has " +
                            std::to_string(ref.labels.size())});
    return;
  }
  std::map<std::string, std::size_t> at;
  for (std::size_t k = 0; k < g.labels.size(); ++k) at[g.labels[k]] = k;
  std::set<std::string> refSet(ref.labels.begin(), ref.labels.end());
  bool bad = false;
  for (std::size_t k = 0; k < g.labels.size(); ++k)
    if (!refSet.count(g.labels[k])) {
      std::string known;
      for (const auto& l : ref.labels) known += (known.empty() ? "" : ", ") + l;
      issues.push_back({g.file, g.rows[k].front().line, "landmark_files",
                        "landmark label '" + g.labels[k] + "' is not one of the first shape's (" + ref.file + ": " +
                            known + ")"});
      bad = true;
    }
  for (std::size_t k = 0; k < ref.labels.size(); ++k)
    if (!at.count(ref.labels[k])) {
      issues.push_back({g.file, 0, "landmark_files",
                        "no landmark '" + ref.labels[k] + "' (" + ref.file + " has it on line " +
                            std::to_string(ref.rows[k].front().line) + ")"});
      bad = true;
    }
  if (bad) return;
  LabelledLandmarks out = g;
  for (std::size_t k = 0; k < ref.labels.size(); ++k) {
    out.labels[k] = ref.labels[k];
    out.rows[k] = g.rows[at[ref.labels[k]]];
  }
  g = std::move(out);
}

/// The feature surface of one domain.
std::shared_ptr<const LocatedSurface> featureSurface(const SurfaceDomain<3>& domain, int dom, bool attributes,
                                                     const OptimizeSettings& s) {
  const std::string& input = s.inputs[std::size_t(dom)];
  const SurfaceFeatureSettings& f = s.surfaceFeatures;
  const std::string meshFile = f.meshFiles.empty() ? std::string() : f.meshFiles[std::size_t(dom)];
  const auto* geo = dynamic_cast<const GeodesicSurfaceDomain*>(&domain);
  const SurfaceDomain<3>& base = geo ? geo->inner() : domain;
  try {
    if (!meshFile.empty()) return std::make_shared<const LocatedSurface>(readMesh(meshFile));
    if (attributes) {
      if (!dynamic_cast<const MeshSurfaceDomain*>(&base))
        throw InvalidArgument(input + ": per-vertex attributes on an image domain need <mesh_files> (the mesh whose "
                                      "vertices the values belong to)");
      return std::make_shared<const LocatedSurface>(readMesh(input));
    }
    if (geo) return geo->locatedSurface();
    const int type = dom % s.domainsPerShape;
    return std::make_shared<const LocatedSurface>(
        geodesicSurface(base, input, s, s.schedule.numberOfParticles[std::size_t(type)]));
  } catch (const InvalidArgument& e) {
    throw InvalidArgument((meshFile.empty() ? input : meshFile) + ": feature surface mesh: " + e.what());
  }
}

/// The landmark distance fields of one domain (labels already matched), numVertices x T.
Eigen::MatrixXd landmarkFields(const LocatedSurface& surf, const LabelledLandmarks& g, const std::string& input,
                               double tolerance, const SurfaceFeatureSettings& f, std::vector<ParseIssue>& issues,
                               SurfaceFeatureDomainInfo& info) {
  std::vector<SurfaceLandmark> marks(g.labels.size());
  for (std::size_t k = 0; k < g.labels.size(); ++k) {
    marks[k].polyline = f.polylines && g.rows[k].size() > 1;
    for (const LandmarkRow& r : g.rows[k]) {
      double dist = 0;
      const SurfacePoint p = surf.closestPoint(r.x, &dist);
      info.maxSnap = std::max(info.maxSnap, dist);
      ++info.landmarkPoints;
      if (!(dist <= tolerance)) {
        issues.push_back({g.file, r.line, "landmark_files",
                          "landmark '" + g.labels[k] + "' is " + num(dist) + " from the surface of " + input +
                              ", more than the snap tolerance " + num(tolerance) + " (<landmark_snap_tolerance>)"});
        continue;
      }
      if (surf.componentOfFace(p.face) != 0) {
        issues.push_back({g.file, r.line, "landmark_files",
                          "landmark '" + g.labels[k] + "' lies on another component of the surface of " + input +
                              " (component of " + std::to_string(surf.componentFaces(surf.componentOfFace(p.face))) +
                              " faces; the particles live on the largest, of " +
                              std::to_string(surf.componentFaces(0)) + " faces)"});
        continue;
      }
      marks[k].points.push_back(p);
    }
  }
  const int T = int(marks.size());
  Eigen::MatrixXd values(surf.numVertices(), T);
  for (const auto& m : marks)
    if (m.points.empty()) return values;  // issues already recorded
  const MeshFIM fim(surf.mesh());
  std::vector<FimStatistics> stats;
  const auto fields = surfaceLandmarkDistances(fim, surf.mesh(), marks, FimOptions{}, &stats);
  for (int k = 0; k < T; ++k) {
    if (!stats[std::size_t(k)].converged) ++info.unconvergedFields;
    double maxFinite = 0;
    for (double d : fields[std::size_t(k)])
      if (std::isfinite(d)) maxFinite = std::max(maxFinite, d);
    // vertices the front never reached (other components): the largest distance reached
    for (int v = 0; v < surf.numVertices(); ++v) {
      const double d = fields[std::size_t(k)][std::size_t(v)];
      values(v, k) = std::isfinite(d) ? d : maxFinite;
    }
  }
  return values;
}

/// The scalar attributes of one domain, numVertices x A.
Eigen::MatrixXd attributeValues(const LocatedSurface& surf, int dom, int type, const OptimizeSettings& s,
                                std::vector<std::string>& names) {
  const SurfaceFeatureSettings& f = s.surfaceFeatures;
  const int dps = s.domainsPerShape;
  const int A = s.attributesPerDomain[std::size_t(type)];
  int before = 0;  // attributes of the domain types before `type`
  for (int d = 0; d < type; ++d) before += s.attributesPerDomain[std::size_t(d)];
  int perShape = 0;
  for (int d = 0; d < dps; ++d) perShape += s.attributesPerDomain[std::size_t(d)];
  Eigen::MatrixXd values(surf.numVertices(), A);
  const std::string& where = f.meshFiles.empty() ? s.inputs[std::size_t(dom)] : f.meshFiles[std::size_t(dom)];
  for (int a = 0; a < A; ++a) {
    if (!f.attributePointData.empty()) {
      const std::string& name = f.attributePointData[std::size_t(before + a)];
      const auto it = surf.mesh().pointData.find(name);
      if (it == surf.mesh().pointData.end())
        throw ParseError(where, 0, "attribute_point_data", "the mesh has no point-data array '" + name + "'");
      if (it->second.rows() != surf.numVertices() || it->second.cols() < 1)
        throw ParseError(where, 0, "attribute_point_data", "point-data array '" + name + "' has " +
                                                               std::to_string(it->second.rows()) + " rows for " +
                                                               std::to_string(surf.numVertices()) + " vertices");
      for (int v = 0; v < surf.numVertices(); ++v) {
        values(v, a) = it->second(v, 0);
        if (!std::isfinite(values(v, a)))
          throw ParseError(where, 0, "attribute_point_data", "point-data array '" + name + "': vertex " +
                                                                 std::to_string(v) + " is not a finite number");
      }
      names.push_back(name);
    } else {
      const int shape = dom / dps;
      const std::string& file = f.attributeFiles[std::size_t(shape * perShape + before + a)];
      const std::vector<double> v = readFeatureFile(file);
      if (int(v.size()) != surf.numVertices())
        throw ParseError(file, 0, "attribute_files", std::to_string(v.size()) + " values but the mesh of " + where +
                                                         " has " + std::to_string(surf.numVertices()) + " vertices");
      for (int k = 0; k < surf.numVertices(); ++k) values(k, a) = v[std::size_t(k)];
      names.push_back(file);
    }
  }
  return values;
}

}  // namespace

template <unsigned D>
typename FeatureShapeMatrix<D>::FeatureList surfaceFeatures(const OptimizeSettings& s, const ParticleSystem<D>& system,
                                                            double unit, std::vector<SurfaceFeatureDomainInfo>* info) {
  typename FeatureShapeMatrix<D>::FeatureList out;
  const SurfaceFeatureSettings& f = s.surfaceFeatures;
  const int dps = s.domainsPerShape, nDom = s.totalDomains();
  bool attributes = false;
  if (s.meshBasedAttributes)
    for (int a : s.attributesPerDomain) attributes = attributes || a > 0;
  if (!f.landmarks && !attributes) return out;
  if constexpr (D != 3) {
    (void)system;
    (void)unit;
    (void)info;
    (void)nDom;
    (void)dps;
    throw InvalidArgument(s.parameterFile + ": geodesic landmark and per-vertex attribute features need 3D domains");
  } else {
    // 1. the landmark files: read, grouped, labels matched per domain type (cheap; before any mesh work)
    std::vector<LabelledLandmarks> lm;
    std::vector<ParseIssue> issues;
    if (f.landmarks) {
      for (int dom = 0; dom < nDom; ++dom) lm.push_back(readGrouped(f.landmarkFiles[std::size_t(dom)], f));
      for (int dom = dps; dom < nDom; ++dom) matchLabels(lm[std::size_t(dom)], lm[std::size_t(dom % dps)], issues);
      if (!issues.empty()) throw ParseError(issues);
    }
    // 2. per domain: surface, snapped landmarks and their fields, attribute values
    std::vector<std::shared_ptr<const SurfaceFields>> lmFields, attrFields;
    std::vector<SurfaceFeatureDomainInfo> infos(static_cast<std::size_t>(nDom));
    for (int dom = 0; dom < nDom; ++dom) {
      const auto t0 = std::chrono::steady_clock::now();
      const int type = dom % dps;
      const bool attr = attributes && s.attributesPerDomain[std::size_t(type)] > 0;
      const std::string& input = s.inputs[std::size_t(dom)];
      const auto surf = featureSurface(system.domain(dom), dom, attributes, s);
      SurfaceFeatureDomainInfo& di = infos[std::size_t(dom)];
      di.vertices = surf->numVertices();
      di.faces = surf->numFaces();
      if (f.landmarks) {
        const LabelledLandmarks& g = lm[std::size_t(dom)];
        const double tol = f.snapTolerance >= 0 ? f.snapTolerance : 2.0 * system.domain(dom).spacing();
        Eigen::MatrixXd values = landmarkFields(*surf, g, input, tol, f, issues, di);
        di.landmarks = int(g.labels.size());
        if (issues.empty()) lmFields.push_back(std::make_shared<const SurfaceFields>(surf, std::move(values), g.labels));
      }
      if (attributes) {
        std::vector<std::string> names;
        Eigen::MatrixXd values = attr ? attributeValues(*surf, dom, type, s, names) : Eigen::MatrixXd::Zero(surf->numVertices(), 1);
        if (!attr) names.push_back("none");
        di.attributes = attr ? int(values.cols()) : 0;
        attrFields.push_back(std::make_shared<const SurfaceFields>(surf, std::move(values), names));
      }
      di.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (issues.empty())
        log::info(input + ": surface features: " + std::to_string(di.vertices) + " vertices, " +
                  std::to_string(di.landmarks) + " landmarks (" + std::to_string(di.landmarkPoints) +
                  " points, largest snap " + num(di.maxSnap) + "), " + std::to_string(di.attributes) +
                  " attributes, " + num(di.seconds) + " s");
      if (di.unconvergedFields > 0)
        log::warning(input + ": " + std::to_string(di.unconvergedFields) + " landmark fields did not converge");
    }
    if (!issues.empty()) throw ParseError(issues);
    const FieldGradient mode = f.faceGradient ? FieldGradient::Face : FieldGradient::Vertex;
    if (f.landmarks) {
      SurfaceFieldFeature::Options o;
      o.gradient = mode;
      o.applyLog = f.applyLog;
      int rows = 0;
      for (const auto& F : lmFields) rows = std::max(rows, F->numFields());
      for (int d = 0; d < dps; ++d)
        o.scales.push_back(Vector::Constant(rows, f.landmarkScale / (f.applyLog ? 1.0 : unit)));
      out.push_back(std::make_shared<SurfaceFieldFeature>(lmFields, o));
    }
    if (attributes) {
      SurfaceFieldFeature::Options o;
      o.gradient = mode;
      int rows = 0;
      for (const auto& F : attrFields) rows = std::max(rows, F->numFields());
      // attribute_scales: per domain type xyz (3), normals (3), then its attributes
      std::size_t at = 0;
      for (int d = 0; d < dps; ++d) {
        const auto on = [&](const std::vector<bool>& v) { return std::size_t(d) < v.size() && v[std::size_t(d)]; };
        at += 3 * (std::size_t(on(s.useXyz)) + std::size_t(on(s.useNormals)));
        Vector sc = Vector::Zero(rows);
        for (int a = 0; a < s.attributesPerDomain[std::size_t(d)]; ++a) sc[a] = s.attributeScales.at(at++);
        o.scales.push_back(sc);
      }
      out.push_back(std::make_shared<SurfaceFieldFeature>(attrFields, o));
    }
    if (info) *info = infos;
    return out;
  }
}

template FeatureShapeMatrix<2>::FeatureList surfaceFeatures<2>(const OptimizeSettings&, const ParticleSystem<2>&, double,
                                                               std::vector<SurfaceFeatureDomainInfo>*);
template FeatureShapeMatrix<3>::FeatureList surfaceFeatures<3>(const OptimizeSettings&, const ParticleSystem<3>&, double,
                                                               std::vector<SurfaceFeatureDomainInfo>*);

}  // namespace pssm::detail
