#include "GeodesicsParameters.h"

#include <limits>

#include "pssm/Common/Exceptions.h"

namespace pssm::geodesics {

const ParameterTable& geodesicsParameterTable() {
  static const ParameterTable table = [] {
    ParameterTable t("geodesics",
                     "pssm-geodesics: geodesic distance fields on a triangle mesh with MeshFIM (distance from source "
                     "vertices, surface points or a vertex chain; one field per landmark). Command-line flags override "
                     "these tags.");
    t.add("mode", ParamType::String, "distance",
          "`distance`: one field from all sources together; `landmarks`: one field per landmark point.");
    t.add("mesh", ParamType::Path, "", "Input triangle mesh (.vtk, .vtp, .ply, .stl, .obj, .off).").input();
    t.add("source_vertices", ParamType::IntList, "",
          "Source vertex indices (0-based); each is a point source (virtual-source update).");
    t.add("source_points", ParamType::Path, "",
          "Particle file of source points; each is moved to its closest surface point and is a point source.")
        .input();
    t.add("curve_vertices", ParamType::IntList, "",
          "A chain of vertices forming one curve source (planar updates: the front of a curve is a plane wave).");
    t.add("curve_points", ParamType::Path, "",
          "Particle file of a polyline (3D points in order) forming one curve source: sampled at half an edge "
          "length, moved onto the surface.")
        .input();
    t.add("landmarks", ParamType::Path, "",
          "Particle file of landmarks (mode landmarks): one field `landmark_<k>` per landmark, from its closest "
          "surface point.")
        .input();
    t.add("output", ParamType::Path, "",
          "Output mesh with the fields as point-data arrays (.vtk or .vtp keep them).");
    t.add("csv", ParamType::Path, "", "Output CSV: one row per vertex, 17 significant digits.");
    t.add("array_name", ParamType::String, "distance", "Name of the field in mode distance.");
    t.add("max_distance", ParamType::Double, "0",
          "Stop distance d_max in mesh units (0 = whole mesh); vertices beyond it are written as inf.")
        .atLeast(0);
    t.add("local_update", ParamType::String, "virtual_source",
          "`virtual_source` (accurate for point sources) or `planar` (first-order Hopf-Lax update everywhere).");
    t.add("tolerance", ParamType::Double, "1e-6", "Convergence tolerance relative to the mean edge length.")
        .range(1e-15, 1e-2);
    t.add("speed_array", ParamType::String, "",
          "Name of a point-data array of the mesh holding the per-vertex speed (> 0); empty = unit speed.");
    t.add("repair_mesh", ParamType::Bool, "true",
          "Merge duplicate vertices and drop degenerate/duplicate faces before solving (vertex indices then refer "
          "to the repaired mesh; a summary is logged when anything changed).");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const std::string mode = p.getString("mode");
      if (mode != "distance" && mode != "landmarks")
        issues.push_back(p.issue("mode", "mode must be 'distance' or 'landmarks', not '" + mode + "'"));
      const std::string u = p.getString("local_update");
      if (u != "virtual_source" && u != "planar")
        issues.push_back(p.issue("local_update", "local_update must be 'virtual_source' or 'planar', not '" + u + "'"));
      if (mode == "landmarks" && p.getString("landmarks").empty())
        issues.push_back(p.issue("landmarks", "mode landmarks needs a landmarks file (--landmarks or <landmarks>)"));
      if (mode == "distance" && p.getIntList("source_vertices").empty() && p.getString("source_points").empty() &&
          p.getIntList("curve_vertices").empty() && p.getString("curve_points").empty())
        issues.push_back(p.issue("source_vertices", "mode distance needs sources: --source-vertices, --source-points, "
                                                    "--curve-vertices or --curve-points"));
      if (p.getString("output").empty() && p.getString("csv").empty())
        issues.push_back(p.issue("output", "no output: give --output (mesh) and/or --csv"));
    });
    return t;
  }();
  return table;
}

RunOptions runOptions(const Parameters& p) {
  RunOptions o;
  o.mode = p.getString("mode");
  o.mesh = p.getPath("mesh");
  if (o.mesh.empty()) throw InvalidArgument("no mesh given: use --mesh FILE or <mesh>");
  o.output = p.getPath("output");
  o.csv = p.getPath("csv");
  o.landmarks = p.getPath("landmarks");
  o.sourcePoints = p.getPath("source_points");
  o.curvePoints = p.getPath("curve_points");
  o.speedArray = p.getString("speed_array");
  o.arrayName = p.getString("array_name");
  o.sourceVertices = p.getIntList("source_vertices");
  o.curveVertices = p.getIntList("curve_vertices");
  o.repair = p.getBool("repair_mesh");
  const double dmax = p.getDouble("max_distance");
  o.fim.stopDistance = dmax > 0 ? dmax : std::numeric_limits<double>::infinity();
  o.fim.update = p.getString("local_update") == "planar" ? LocalUpdate::Planar : LocalUpdate::VirtualSource;
  o.fim.tolerance = p.getDouble("tolerance");
  return o;
}

}  // namespace pssm::geodesics
