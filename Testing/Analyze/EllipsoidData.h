#pragma once
// The 15 world particle files of the reference system's evaluation tests
// (shared/data/shapeworks/ellipsoid_particles), as a D x N shape matrix.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pssm/IO/ParticleFile.h"

namespace pssm::test {

inline std::vector<std::string> ellipsoidParticleFiles() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(PSSM_SHARED_DATA_DIR) +
                                                           "/shapeworks/ellipsoid_particles"))
    if (e.path().extension() == ".particles") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

inline Matrix ellipsoidShapes() {
  const auto files = ellipsoidParticleFiles();
  const auto sets = readParticleSet(files, 3);
  Matrix P(sets.front().rows() * 3, Eigen::Index(sets.size()));
  for (std::size_t i = 0; i < sets.size(); ++i)
    for (Eigen::Index j = 0; j < sets[i].rows(); ++j)
      for (int d = 0; d < 3; ++d) P(3 * j + d, Eigen::Index(i)) = sets[i](j, d);
  return P;
}

}  // namespace pssm::test
