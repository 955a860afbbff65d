// pssm-geodesics: MeshFIM geodesic distance fields on a triangle mesh.
//   pssm-geodesics distance --mesh M --source-vertices i,j,... --csv out.csv
//   pssm-geodesics landmarks --mesh M --landmarks file.particles --output out.vtk --csv out.csv
//   pssm-geodesics [mode] params.xml [flags]        (flags override the XML tags)
#include <algorithm>
#include <optional>

#include "GeodesicsParameters.h"
#include "GeodesicsRun.h"
#include "ToolMain.h"
#include "pssm/Common/Exceptions.h"

int main(int argc, char** argv) {
  using namespace pssm;
  tool::Tool tool("pssm-geodesics",
                  "Geodesic distance fields on a triangle mesh with MeshFIM (see docs/algorithms/meshfim.md)");
  const ParameterTable& table = geodesics::geodesicsParameterTable();
  tool.addTable(table);
  std::optional<std::string> mode, mesh, sources, points, curve, curvePoints, landmarks, output, csv, update, speedArray;
  std::optional<double> maxDistance, tolerance;
  tool.app().add_option("mode", mode, "distance | landmarks (overrides <mode>; may be left out before a parameter file)");
  tool.addParameterFile(false);
  tool.app().add_option("--mesh", mesh, "Input mesh (overrides <mesh>)");
  tool.app().add_option("--source-vertices", sources, "Comma-separated source vertex indices");
  tool.app().add_option("--source-points", points, "Particle file of source points");
  tool.app().add_option("--curve-vertices", curve, "Comma-separated vertex chain of a curve source");
  tool.app().add_option("--curve-points", curvePoints, "Particle file of a polyline curve source");
  tool.app().add_option("--landmarks", landmarks, "Particle file of landmarks (mode landmarks)");
  tool.app().add_option("-o,--output", output, "Output mesh with point-data arrays (.vtk/.vtp)");
  tool.app().add_option("--csv", csv, "Output CSV (one row per vertex)");
  tool.app().add_option("--max-distance", maxDistance, "Stop distance d_max (0 = whole mesh)");
  tool.app().add_option("--update", update, "virtual_source | planar");
  tool.app().add_option("--tolerance", tolerance, "Convergence tolerance relative to the mean edge length");
  tool.app().add_option("--speed-array", speedArray, "Point-data array with the per-vertex speed");
  return tool.main(argc, argv, [&]() -> int {
    std::string paramFile = tool.parameterFile();
    if (mode && *mode != "distance" && *mode != "landmarks") {
      if (!paramFile.empty())
        throw InvalidArgument("unknown mode '" + *mode + "': expected 'distance' or 'landmarks'");
      paramFile = *mode;  // "pssm-geodesics params.xml": the only positional is the parameter file
      mode.reset();
    }
    Parameters params = paramFile.empty() ? Parameters(table) : parseParameterFile(paramFile, table);
    auto override = [&](const std::string& key, const std::string& flag, std::string value) {
      try {
        params.set(key, value);
      } catch (const ParseError& e) {
        throw ParseError("command line", 0, key, flag + ": " + e.issues().front().message);
      }
    };
    auto list = [](std::string s) {
      std::replace(s.begin(), s.end(), ',', ' ');
      return s;
    };
    if (mode) override("mode", "mode", *mode);
    if (mesh) override("mesh", "--mesh", *mesh);
    if (sources) override("source_vertices", "--source-vertices", list(*sources));
    if (points) override("source_points", "--source-points", *points);
    if (curve) override("curve_vertices", "--curve-vertices", list(*curve));
    if (curvePoints) override("curve_points", "--curve-points", *curvePoints);
    if (landmarks) override("landmarks", "--landmarks", *landmarks);
    if (output) override("output", "--output", *output);
    if (csv) override("csv", "--csv", *csv);
    if (maxDistance) override("max_distance", "--max-distance", formatDouble(*maxDistance));
    if (update) override("local_update", "--update", *update);
    if (tolerance) override("tolerance", "--tolerance", formatDouble(*tolerance));
    if (speedArray) override("speed_array", "--speed-array", *speedArray);
    std::vector<ParseIssue> issues;
    params.validate(issues, {});
    if (!issues.empty()) throw ParseError(issues);
    const geodesics::RunOptions options = geodesics::runOptions(params);
    if (tool.dumpPath().empty()) geodesics::checkFiles(options, paramFile);
    if (tool.handleStandardModes(params)) return 0;
    return geodesics::run(options);
  });
}
