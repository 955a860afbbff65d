#include "RunOutputs.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pssm/Common/FileNames.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/IO/ParticleFile.h"

namespace fs = std::filesystem;

namespace pssm::detail {

std::string energyLogHeader() {
  return "phase,iteration,sampling_energy,correspondence_energy,total_energy,alpha,mean_step,rejected,coverage";
}

std::string energyLogRow(const IterationRecord& r) {
  std::ostringstream o;
  o << r.phase << ',' << r.iteration << ',' << formatDouble17(r.samplingEnergy) << ','
    << formatDouble17(r.correspondenceEnergy) << ',' << formatDouble17(r.totalEnergy) << ','
    << formatDouble17(r.alpha) << ',' << formatDouble17(r.meanStep) << ',' << r.rejected << ',';  // coverage: filled at a phase's end
  return o.str();
}

void writeEnergyLog(const std::string& path, const std::vector<std::string>& rows) {
  writeFileAtomically(path, [&](std::ostream& o) {
    o << energyLogHeader() << '\n';
    for (const auto& r : rows) o << r << '\n';
  });
}

template <unsigned D>
void writeParticleFiles(const ParticleSystem<D>& system, const std::vector<std::string>& inputs, const std::string& dir,
                        const std::string& pointsPrefix, std::vector<std::string>* localFiles,
                        std::vector<std::string>* worldFiles) {
  fs::create_directories(dir);
  for (int dom = 0; dom < system.numDomains(); ++dom) {
    const std::string stem = (fs::path(dir) / subjectStem(inputs[std::size_t(dom)])).string();
    const PointMatrix local = system.localPositions(dom);
    const PointMatrix world = system.worldPositions(dom);
    for (const auto& in : inputs) {
      ensureNotOverwritingInput(stem + "_local.particles", in);
      ensureNotOverwritingInput(stem + "_world.particles", in);
    }
    writeParticles(stem + "_local.particles", local);
    writeParticles(stem + "_world.particles", world);
    if (localFiles) localFiles->push_back(stem + "_local.particles");
    if (worldFiles) worldFiles->push_back(stem + "_world.particles");
    if (!pointsPrefix.empty()) {
      const fs::path prefix = fs::path(pointsPrefix).is_absolute() ? fs::path(pointsPrefix) : fs::path(dir) / pointsPrefix;
      if (prefix.has_parent_path()) fs::create_directories(prefix.parent_path());
      writeParticles(prefix.string() + "." + std::to_string(dom) + ".lpts", local);
      writeParticles(prefix.string() + "." + std::to_string(dom) + ".wpts", world);
    }
  }
}

template <unsigned D>
Matrix4 toMatrix4(const TransformD<D>& T) {
  if constexpr (D == 3) {
    return T;
  } else {
    Matrix4 M = Matrix4::Identity();
    M.topLeftCorner<2, 2>() = T.template topLeftCorner<2, 2>();
    M.block<2, 1>(0, 3) = T.template topRightCorner<2, 1>();
    return M;
  }
}

template <unsigned D>
TransformD<D> fromMatrix4(const Matrix4& M) {
  if constexpr (D == 3) {
    return M;
  } else {
    TransformD<2> T = TransformD<2>::Identity();
    T.template topLeftCorner<2, 2>() = M.topLeftCorner<2, 2>();
    T.template topRightCorner<2, 1>() = M.block<2, 1>(0, 3);
    return T;
  }
}

template <unsigned D>
void writeTransforms(const ParticleSystem<D>& system, const std::string& path) {
  std::vector<Matrix4> out;
  for (int dom = 0; dom < system.numDomains(); ++dom)
    out.push_back(toMatrix4<D>(system.procrustesTransform(system.shapeOf(dom))));
  writeTransformFile(path, out);
}

namespace {
using Json = nlohmann::ordered_json;  // keys in the order written: the file reads like the run

// JSON has no NaN or infinity: a non-finite number (say, an energy of a run that diverged) is
// written as null, so the summary stays valid JSON and reports what happened.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
}  // namespace

void writeSummary(const std::string& path, const Parameters& params, const RunSummary& s, int threads) {
  Json parameters = Json::object();
  for (const auto& spec : params.table().specs())
    if (params.has(spec.key)) parameters[spec.key] = params.text(spec.key);
  Json phases = Json::array();
  for (const PhaseTiming& p : s.phases)
    phases.push_back({{"name", p.name},
                      {"iterations", p.iterations},
                      {"seconds", number(p.seconds)},
                      {"coverage", number(p.coverage)},
                      {"coverage_mean", number(p.coverageMean)}});
  Json notConverged = Json::array();
  for (const ConvergenceIssue& c : s.notConverged)
    notConverged.push_back({{"what", c.what}, {"where", c.detail}, {"count", c.count}});
  Json geodesics = Json::array();
  for (const auto& g : s.geodesics)
    geodesics.push_back({{"vertices", g.vertices},
                         {"table_radius", number(g.tableRadius)},
                         {"range", number(g.range)},
                         {"mean_edge", number(g.meanEdge)},
                         {"stored_pairs", g.pairs},
                         {"lookup_mib", number(double(g.lookupBytes) / 1048576.0)},
                         {"build_seconds", number(g.buildSeconds)},
                         {"final_interactions", g.interactions},
                         {"final_pairs_across_gaps", g.acrossGap},
                         {"final_interactions_across_gaps", g.acrossGapUsed}});
  Json features = Json::array();
  for (const auto& f : s.surfaceFeatures)
    features.push_back({{"vertices", f.vertices},
                        {"faces", f.faces},
                        {"landmarks", f.landmarks},
                        {"landmark_points", f.landmarkPoints},
                        {"attributes", f.attributes},
                        {"max_snap", number(f.maxSnap)},
                        {"setup_seconds", number(f.setupSeconds)}});
  Json summary = {{"parameters", parameters},
                        {"dimension", s.dimension},
                        {"shapes", s.shapes},
                        {"domains_per_shape", s.domainsPerShape},
                        {"particles_per_domain", s.particles},
                        {"threads", threads},
                        {"total_iterations", s.totalIterations},
                        {"phases", phases},
                        {"final_sampling_energy", number(s.finalSamplingEnergy)},
                        {"final_correspondence_energy", number(s.finalCorrespondenceEnergy)},
                        {"final_alpha", number(s.finalAlpha)},
                        {"final_coverage", number(s.finalCoverage)},
                        {"final_mean_sigma", number(s.finalMeanSigma)},
                        {"not_converged", notConverged}};
  if (!s.surfaceFeatures.empty()) summary["surface_features"] = features;
  if (!s.geodesics.empty()) {
    summary["geodesics"] = geodesics;
    summary["final_geodesic_update_fraction"] =
        number(s.finalUpdates ? double(s.finalIntrinsicUpdates) / double(s.finalUpdates) : 0.0);
  }
  // Strings that are not valid UTF-8 (a file name in another encoding) get U+FFFD rather than
  // failing the run at its last step; valid UTF-8 is kept as is (no \u escapes).
  const std::string text = summary.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

template void writeParticleFiles<2>(const ParticleSystem<2>&, const std::vector<std::string>&, const std::string&,
                                    const std::string&, std::vector<std::string>*, std::vector<std::string>*);
template void writeParticleFiles<3>(const ParticleSystem<3>&, const std::vector<std::string>&, const std::string&,
                                    const std::string&, std::vector<std::string>*, std::vector<std::string>*);
template void writeTransforms<2>(const ParticleSystem<2>&, const std::string&);
template void writeTransforms<3>(const ParticleSystem<3>&, const std::string&);
template Matrix4 toMatrix4<2>(const TransformD<2>&);
template Matrix4 toMatrix4<3>(const TransformD<3>&);
template TransformD<2> fromMatrix4<2>(const Matrix4&);
template TransformD<3> fromMatrix4<3>(const Matrix4&);

}  // namespace pssm::detail
