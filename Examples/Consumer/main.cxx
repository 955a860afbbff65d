// Writes a particle file with ParticleSSM's IO library, reads it back and checks every
// coordinate, reads a parameter file through a parameter table of its own, and round-trips a
// transform file. It links ParticleSSM::IO only: no ITK or VTK on its compile or link line
// (Testing/Consumer checks that). Images and meshes: see Examples/ConsumerImageMesh.
// Exit code 0 when everything round-trips, 1 otherwise.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Version.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/IO/Parameters.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer <work-folder>\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  try {
    // 64 points on a helix, with coordinates that need all 17 digits
    pssm::PointMatrix points(64, 3);
    for (int i = 0; i < 64; ++i) {
      const double t = 0.1 * i;
      points.row(i) << std::cos(t) / 3.0, std::sin(t) / 7.0, t * M_PI;
    }
    const std::string file = (dir / "helix.particles").string();
    pssm::writeParticles(file, points);
    const pssm::PointMatrix back = pssm::readParticles(file, 3);
    if (back.rows() != points.rows() || !(back.array() == points.array()).all()) {
      std::cerr << "consumer: particles did not read back identically\n";
      return 1;
    }

    pssm::ParameterTable table("consumer", "A downstream tool's own parameters.");
    table.add("number_of_particles", pssm::ParamType::Int, "64", "Particles per shape.").atLeast(1);
    table.add("point_files", pssm::ParamType::PathList, "", "Particle files.").input();
    std::ofstream(dir / "consumer.xml") << "<?xml version=\"1.0\" ?>\n<number_of_particles>64</number_of_particles>\n"
                                           "<point_files>helix.particles</point_files>\n";
    const pssm::Parameters params = pssm::parseParameterFile((dir / "consumer.xml").string(), table);
    const auto sets = pssm::readParticleSet(params.getPathList("point_files"), 3);
    if (sets.size() != 1 || sets[0].rows() != params.getInt("number_of_particles")) {
      std::cerr << "consumer: parameter file did not resolve to the particle file\n";
      return 1;
    }
    std::vector<pssm::Matrix4> transforms(2, pssm::Matrix4::Identity());
    transforms[1](0, 3) = 1.0 / 3.0;
    transforms[1](1, 1) = -M_PI;
    pssm::writeTransformFile((dir / "transforms").string(), transforms);
    const auto transformsBack = pssm::readTransformFile((dir / "transforms").string());
    if (transformsBack.size() != 2 || transformsBack[1] != transforms[1]) {
      std::cerr << "consumer: transforms did not read back identically\n";
      return 1;
    }
    std::cout << "consumer: ParticleSSM " << PSSM_VERSION_STRING << ": " << back.rows()
              << " particles read back identically\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "consumer: error: " << e.what() << "\n";
    return pssm::exitCodeFor(e);
  }
}
