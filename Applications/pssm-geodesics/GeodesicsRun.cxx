#include "GeodesicsRun.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Mesh/LandmarkDistance.h"
#include "pssm/Mesh/MeshRepair.h"

namespace pssm::geodesics {

namespace {

std::vector<Eigen::Vector3d> readPoints(const std::string& path) {
  const PointMatrix P = readParticles(path, 3);
  if (P.rows() == 0) throw InvalidArgument(path + ": the file holds no points");
  std::vector<Eigen::Vector3d> out(P.rows());
  for (int i = 0; i < P.rows(); ++i) out[i] = P.row(i).transpose();
  return out;
}

void writeCsv(const std::string& path, const std::vector<std::string>& names,
              const std::vector<std::vector<double>>& fields, int n) {
  writeFileAtomically(path, [&](std::ostream& o) {
    o << "vertex";
    for (const auto& name : names) o << ',' << name;
    o << '\n';
    for (int i = 0; i < n; ++i) {
      o << i;
      for (const auto& f : fields) o << ',' << formatDouble17(f[i]);
      o << '\n';
    }
  });
}

}  // namespace

void checkFiles(const RunOptions& o, const std::string& parameterFile) {
  ensureOutputsSafe({{o.output, "--output"}, {o.csv, "--csv"}},
                    {{o.mesh, "mesh"},
                     {o.landmarks, "landmarks"},
                     {o.sourcePoints, "source points"},
                     {o.curvePoints, "curve points"},
                     {parameterFile, "parameter file"}});
  checkMeshFile(o.mesh);
}

int run(const RunOptions& o) {
  TriangleMesh mesh = readMesh(o.mesh);
  if (o.repair) {
    MeshRepairReport report;
    mesh = repairMesh(mesh, {}, &report);
    if (report.changed()) log::warning(o.mesh + ": " + report.summary() + "; vertex indices refer to the repaired mesh");
  }

  Eigen::VectorXd speed;
  const Eigen::VectorXd* speedPtr = nullptr;
  if (!o.speedArray.empty()) {
    auto it = mesh.pointData.find(o.speedArray);
    if (it == mesh.pointData.end() || it->second.cols() != 1)
      throw InvalidArgument(o.mesh + ": no one-component point-data array named '" + o.speedArray + "' (speed_array)");
    speed = it->second.col(0);
    speedPtr = &speed;
  }
  const MeshFIM fim(mesh, speedPtr);
  const int n = mesh.numVertices();
  log::info(o.mesh + ": " + std::to_string(n) + " vertices, " + std::to_string(mesh.numFaces()) +
            " faces, mean edge " + formatDouble(fim.meanEdgeLength()));

  std::vector<std::string> names;
  std::vector<std::vector<double>> fields;
  if (o.mode == "landmarks") {
    const auto landmarks = readPoints(o.landmarks);
    std::vector<SurfacePoint> placed;
    std::vector<FimStatistics> stats;
    fields = landmarkDistances(fim, mesh, landmarks, o.fim, &placed, &stats);
    for (size_t k = 0; k < stats.size(); ++k)
      if (!stats[k].converged)
        log::warning(o.mesh + ": the distance to landmark " + std::to_string(k) + " did not converge in " +
                     std::to_string(stats[k].sweeps) + " sweeps");
    for (size_t k = 0; k < landmarks.size(); ++k) {
      names.push_back("landmark_" + std::to_string(k));
      const double off = (surfacePosition(mesh, placed[k]) - landmarks[k]).norm();
      log::debug("landmark " + std::to_string(k) + " placed on face " + std::to_string(placed[k].face) + ", " +
                 formatDouble(off) + " from its given position");
    }
  } else {
    std::vector<double> field(n, std::numeric_limits<double>::infinity());
    GeodesicSources points;
    points.vertices = o.sourceVertices;
    if (!o.sourcePoints.empty())
      for (const auto& p : readPoints(o.sourcePoints)) points.points.push_back(closestSurfacePoint(mesh, p));
    if (!points.vertices.empty() || !points.points.empty()) {
      FimStatistics st;
      field = fim.solve(points, o.fim, &st);
      if (!st.converged)
        log::warning(o.mesh + ": the distance field did not converge in " + std::to_string(st.sweeps) + " sweeps");
    }
    auto takeMin = [&](const std::vector<double>& other) {
      for (int i = 0; i < n; ++i) field[i] = std::min(field[i], other[i]);
    };
    if (!o.curveVertices.empty()) takeMin(vertexChainDistance(fim, o.curveVertices, o.fim));
    if (!o.curvePoints.empty()) takeMin(polylineDistance(fim, mesh, readPoints(o.curvePoints), o.fim));
    names.push_back(o.arrayName);
    fields.push_back(std::move(field));
  }
  // Beyond the stop distance is "not computed", whatever the overshoot ring holds.
  for (auto& f : fields)
    for (double& d : f)
      if (d > o.fim.stopDistance) d = std::numeric_limits<double>::infinity();

  if (!o.output.empty()) {
    TriangleMesh out = mesh;
    for (size_t k = 0; k < fields.size(); ++k)
      out.pointData[names[k]] = Eigen::Map<const Eigen::VectorXd>(fields[k].data(), n);
    writeMesh(o.output, out);
    log::info("wrote " + o.output);
  }
  if (!o.csv.empty()) {
    writeCsv(o.csv, names, fields, n);
    log::info("wrote " + o.csv);
  }
  return 0;
}

}  // namespace pssm::geodesics
