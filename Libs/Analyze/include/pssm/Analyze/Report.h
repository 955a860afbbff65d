#pragma once
// The self-contained HTML report of pssm-analyze: one report.html in the output directory with
// its pictures and plots beside it in a subfolder (relative links, no external resources).
// docs/algorithms/report.md lists what it shows.
#include <string>

#include "pssm/Analyze/AnalysisResults.h"
#include "pssm/Analyze/Reconstruction.h"

namespace pssm {

struct ReportOptions {
  std::string title = "ParticleSSM shape analysis";  ///< page title and first heading
  std::string imageDir = "report_files";  ///< subfolder of the output directory for SVG/PNG files
  int pictureSize = 250;                  ///< shape pictures are pictureSize x pictureSize pixels
  double pictureSigma = 2.0;              ///< modes are pictured at mean +- pictureSigma sqrt(lambda)
  int maxModesPictured = 3;               ///< leading modes pictured
  int maxVarianceRows = 30;               ///< rows of the variance table (the CSVs have all)
  /// Surfaces: reconstructed, written to <output>/meshes/ (when writeMeshes) and pictured.
  bool reconstructSurfaces = true;
  bool writeMeshes = true;
  ReconstructionOptions reconstruction;
};

/// Reconstructs surfaces (unless disabled), renders plots and pictures and writes
/// `outputDir`/report.html. Files already in `outputDir` (CSV, particle files, meshes) are linked
/// from the report, so call it after the other outputs are written. Throws IOError when a file
/// cannot be written, InvalidArgument for inconsistent results.
void writeReport(const AnalysisResults& results, const std::string& outputDir, const ReportOptions& options);

}  // namespace pssm
