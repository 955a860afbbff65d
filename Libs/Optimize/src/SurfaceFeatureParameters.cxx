#include "SurfaceFeatureParameters.h"

#include <numeric>
#include <string>

namespace pssm {

void addSurfaceFeatureTags(ParameterTable& t) {
  using T = ParamType;
  t.add("use_geodesic_landmark_features", T::Bool, "0",
        "1: each particle also carries its geodesic distances to the landmarks of its shape (landmark_files; "
        "dissertation Ch. 6, eqs. 2-3): MeshFIM fields on the domain's surface mesh, interpolated on the triangle "
        "the particle lies on, scaled by geodesic_landmark_scale; together with the positions unless use_xyz is 0 "
        "(3D only; docs/algorithms/landmark-features.md).");
  t.addNoDefault("landmark_files", T::PathList,
                 "With use_geodesic_landmark_features: one landmark file per domain (inputs order): the reference's "
                 "particle format (x y z per line; labels from landmark_labels, else the row index) or a .csv with "
                 "columns label, x, y, z. Points sharing a label are one landmark (a curve or point set: the "
                 "distance to the set). Each shape's domain must have the same labels as the first shape's domain "
                 "of its type, in any order.")
      .input();
  t.addNoDefault("landmark_labels", T::StringList,
                 "Labels of the rows of particle-format landmark files (one per row, the same for every file); rows "
                 "with one label form one landmark curve.");
  t.add("geodesic_landmark_scale", T::Double, "1",
        "With use_geodesic_landmark_features: feature units per shape-space unit (voxel spacing) of geodesic "
        "distance (with apply_log: per unit of log distance).")
      .atLeast(0);
  t.add("apply_log", T::Bool, "0",
        "With use_geodesic_landmark_features: the features are log(d + h), h the surface mesh's mean edge length "
        "(the reference's landmark tool takes log(d + 1e-5)); the Jacobian is then grad d / (d + h).");
  t.add("landmark_curves", T::String, "points",
        "With use_geodesic_landmark_features, how the points of one label form a landmark: 'points' (an unordered "
        "set: the distance to its nearest point) or 'polyline' (joined in file order: the distance to the curve).");
  t.add("landmark_snap_tolerance", T::Double, "-1",
        "Largest distance (physical units) from a landmark point to the surface mesh it is snapped onto; farther is "
        "an error naming the file and line. Negative: twice the domain's spacing (voxel, or mean mesh edge).");
  t.add("feature_gradient", T::String, "vertex",
        "Jacobian of the landmark and scalar features: 'vertex' (per-vertex gradients, area-weighted means of the "
        "incident faces', interpolated on the triangle: continuous across edges) or 'face' (the gradient of the "
        "linear interpolant: exact, but constant on each face and jumping at its edges).");
  t.addNoDefault("mesh_files", T::PathList,
                 "The surface mesh of each domain (inputs order) the landmark and scalar features are computed on, in "
                 "the domain's coordinates; the vertices attribute_files refer to. Not given: a mesh domain's own "
                 "mesh; an image domain's distance-transform surface (geodesics_enabled rules; landmark features "
                 "only).")
      .input();
  t.addNoDefault("attribute_files", T::PathList,
                 "With mesh_based_attributes and attributes_per_domain: the reference's .fea files (uint32 count, "
                 "float32 per vertex of the domain's mesh), per domain (inputs order) its attributes_per_domain "
                 "files.")
      .input();
  t.addNoDefault("attribute_point_data", T::StringList,
                 "Instead of attribute_files: point-data array names of the domain meshes (mesh domain inputs or "
                 "mesh_files), per domain type its attributes_per_domain names (the first column of each array).");
  t.addIgnored("attribute_grad_files", T::PathList,
               "Mesh feature gradients: ParticleSSM computes the gradients from the values (feature_gradient).");
}

namespace {
std::size_t count(const Parameters& p, const std::string& key) {
  if (!p.has(key)) return 0;
  if (key == "use_xyz") return p.getBoolList(key).size();
  if (key == "landmark_labels" || key == "attribute_point_data") return p.getStringList(key).size();
  return p.getPathList(key).size();
}
}  // namespace

void checkSurfaceFeatures(const Parameters& p, std::vector<ParseIssue>& out) {
  const std::size_t nIn = count(p, "inputs");
  const std::size_t dps = std::size_t(std::max(1, p.getInt("domains_per_shape")));
  const bool landmarks = p.getBool("use_geodesic_landmark_features");
  if (landmarks) {
    if (!p.has("landmark_files"))
      out.push_back(p.issue("use_geodesic_landmark_features",
                            "<use_geodesic_landmark_features> 1 needs <landmark_files> (one per input)"));
    else if (count(p, "landmark_files") != nIn)
      out.push_back(p.issue("landmark_files", "<landmark_files> has " + std::to_string(count(p, "landmark_files")) +
                                                  " files but <inputs> has " + std::to_string(nIn) +
                                                  " (one per shape and domain)"));
    if (p.has("use_xyz") && count(p, "use_xyz") != dps && !p.getBool("mesh_based_attributes"))
      out.push_back(p.issue("use_xyz", "<use_xyz> has " + std::to_string(count(p, "use_xyz")) +
                                           " entries but <domains_per_shape> is " + std::to_string(dps)));
  }
  const std::string curves = p.getString("landmark_curves");
  if (curves != "points" && curves != "polyline")
    out.push_back(p.issue("landmark_curves", "<landmark_curves> '" + curves + "' is not one of: points, polyline"));
  const std::string grad = p.getString("feature_gradient");
  if (grad != "vertex" && grad != "face")
    out.push_back(p.issue("feature_gradient", "<feature_gradient> '" + grad + "' is not one of: vertex, face"));
  if (p.has("mesh_files") && count(p, "mesh_files") != nIn)
    out.push_back(p.issue("mesh_files", "<mesh_files> has " + std::to_string(count(p, "mesh_files")) +
                                            " files but <inputs> has " + std::to_string(nIn)));
  long scalars = 0;
  std::vector<int> perType;
  if (p.getBool("mesh_based_attributes") && p.has("attributes_per_domain")) {
    perType = p.getIntList("attributes_per_domain");
    scalars = std::accumulate(perType.begin(), perType.end(), 0L);
  }
  if (scalars > 0 && perType.size() == dps && nIn % dps == 0) {
    long perShape = scalars;
    if (p.has("attribute_point_data")) {
      if (long(count(p, "attribute_point_data")) != perShape)
        out.push_back(p.issue("attribute_point_data", "<attribute_point_data> has " +
                                                          std::to_string(count(p, "attribute_point_data")) +
                                                          " names; <attributes_per_domain> needs " +
                                                          std::to_string(perShape)));
      if (p.has("attribute_files"))
        out.push_back(p.issue("attribute_files", "give <attribute_files> or <attribute_point_data>, not both"));
    } else if (!p.has("attribute_files")) {
      out.push_back(p.issue("attributes_per_domain", "<attributes_per_domain> needs <attribute_files> (.fea) or "
                                                     "<attribute_point_data>"));
    } else if (long(count(p, "attribute_files")) != perShape * long(nIn / dps)) {
      out.push_back(p.issue("attribute_files", "<attribute_files> has " + std::to_string(count(p, "attribute_files")) +
                                                   " files; " + std::to_string(nIn / dps) + " shapes with " +
                                                   std::to_string(perShape) + " attributes each need " +
                                                   std::to_string(perShape * long(nIn / dps))));
    }
  } else if (scalars == 0 && (p.given("attribute_files") || p.given("attribute_point_data"))) {
    out.push_back(p.issue(p.given("attribute_files") ? "attribute_files" : "attribute_point_data",
                          "scalar attributes given but <attributes_per_domain> (with <mesh_based_attributes> 1) "
                          "asks for none"));
  }
}

SurfaceFeatureSettings surfaceFeatureSettingsFrom(const Parameters& p) {
  SurfaceFeatureSettings f;
  f.landmarks = p.getBool("use_geodesic_landmark_features");
  if (p.has("landmark_files")) f.landmarkFiles = p.getPathList("landmark_files");
  if (p.has("landmark_labels")) f.landmarkLabels = p.getStringList("landmark_labels");
  f.landmarkScale = p.getDouble("geodesic_landmark_scale");
  f.applyLog = p.getBool("apply_log");
  f.polylines = p.getString("landmark_curves") == "polyline";
  f.snapTolerance = p.getDouble("landmark_snap_tolerance");
  f.faceGradient = p.getString("feature_gradient") == "face";
  if (p.has("mesh_files")) f.meshFiles = p.getPathList("mesh_files");
  if (p.has("attribute_files")) f.attributeFiles = p.getPathList("attribute_files");
  if (p.has("attribute_point_data")) f.attributePointData = p.getStringList("attribute_point_data");
  return f;
}

}  // namespace pssm
