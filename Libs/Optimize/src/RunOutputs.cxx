#include "RunOutputs.h"

#include <filesystem>
#include <sstream>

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
    const std::string stem = (fs::path(dir) / inputStem(inputs[std::size_t(dom)])).string();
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
std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}
}  // namespace

void writeSummary(const std::string& path, const Parameters& params, const RunSummary& s, int threads) {
  std::ostringstream o;
  o << "{\n  \"parameters\": {";
  bool first = true;
  for (const auto& spec : params.table().specs()) {
    if (!params.has(spec.key)) continue;
    o << (first ? "\n" : ",\n") << "    " << jsonString(spec.key) << ": " << jsonString(params.text(spec.key));
    first = false;
  }
  o << "\n  },\n  \"dimension\": " << s.dimension << ",\n  \"shapes\": " << s.shapes
    << ",\n  \"domains_per_shape\": " << s.domainsPerShape << ",\n  \"particles_per_domain\": [";
  for (std::size_t i = 0; i < s.particles.size(); ++i) o << (i ? ", " : "") << s.particles[i];
  o << "],\n  \"threads\": " << threads << ",\n  \"total_iterations\": " << s.totalIterations << ",\n  \"phases\": [";
  for (std::size_t i = 0; i < s.phases.size(); ++i)
    o << (i ? "," : "") << "\n    {\"name\": " << jsonString(s.phases[i].name)
      << ", \"iterations\": " << s.phases[i].iterations << ", \"seconds\": " << formatDouble(s.phases[i].seconds)
      << ", \"coverage\": " << formatDouble(s.phases[i].coverage)
      << ", \"coverage_mean\": " << formatDouble(s.phases[i].coverageMean) << "}";
  o << "\n  ],\n  \"final_sampling_energy\": " << formatDouble17(s.finalSamplingEnergy)
    << ",\n  \"final_correspondence_energy\": " << formatDouble17(s.finalCorrespondenceEnergy)
    << ",\n  \"final_alpha\": " << formatDouble17(s.finalAlpha)
    << ",\n  \"final_coverage\": " << formatDouble(s.finalCoverage) << "\n}\n";
  const std::string text = o.str();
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
