// pssm-bench-anchor-measure: the anchor ellipsoids' quality figures (issue 9's measures, the slow
// test OptimizeAnchorTests) of one set of particle files, for
// Examples/benchmarks/anchor-side-by-side.sh. Prints one line:
//   outside_two_modes_percent <v> spacing_cv <v> mean_abs_dt <v> modes <m1> ... <m5>
// Usage: pssm-bench-anchor-measure <dt folder> <particles folder> [suffix]
//   the files are <dt folder>/<stem>.nrrd and <particles folder>/<stem>_{world,local}<suffix>.particles
//   for every stem of <dt folder> (sorted); suffix defaults to "".
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "OptimizeTestSupport.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: pssm-bench-anchor-measure <dt folder> <particles folder> [suffix]\n";
    return 2;
  }
  const std::string suffix = argc > 3 ? argv[3] : "";
  try {
    std::vector<std::string> stems;
    for (const auto& e : fs::directory_iterator(argv[1]))
      if (e.path().extension() == ".nrrd") stems.push_back(e.path().stem().string());
    std::sort(stems.begin(), stems.end());
    if (stems.empty()) throw std::runtime_error(std::string("no .nrrd in ") + argv[1]);
    std::vector<std::string> world, local, dts;
    for (const auto& s : stems) {
      dts.push_back(std::string(argv[1]) + "/" + s + ".nrrd");
      world.push_back(std::string(argv[2]) + "/" + s + "_world" + suffix + ".particles");
      local.push_back(std::string(argv[2]) + "/" + s + "_local" + suffix + ".particles");
    }
    pssm::Vector modes;
    const double outside = pssm::test::varianceOutsideTwoModes(world, &modes);
    std::printf("outside_two_modes_percent %.4f spacing_cv %.4f mean_abs_dt %.4f modes", 100 * outside,
                pssm::test::spacingCV(local), pssm::test::meanAbsDT(local, dts));
    for (Eigen::Index k = 0; k < modes.size(); ++k) std::printf(" %.2f", modes[k]);
    std::printf("\n");
  } catch (const std::exception& e) {
    std::cerr << "pssm-bench-anchor-measure: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
