// Writes the synthetic report into the folder given as the only argument (for the browser check).
#include <exception>
#include <filesystem>
#include <iostream>

#include "ReportTestData.h"
#include "pssm/Analyze/Report.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: pssm-report-fixture OUTPUT_DIR\n";
    return 2;
  }
  try {
    std::filesystem::create_directories(argv[1]);
    pssm::AnalysisResults r = pssm::reporttest::syntheticEllipsoidResults();
    r.outputDir = argv[1];
    pssm::writeReport(r, argv[1], pssm::ReportOptions());
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
