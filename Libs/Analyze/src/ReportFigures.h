#pragma once
// Private to the report: the plots and shape pictures it embeds (files relative to the output dir).
#include <string>
#include <vector>

#include "pssm/Analyze/AnalysisResults.h"
#include "pssm/Analyze/Reconstruction.h"
#include "pssm/Analyze/Report.h"

namespace pssm::report {

struct Figure {
  std::string file;     ///< relative to the output directory
  std::string caption;
};

/// A row of pictures sharing one colour scale.
struct PictureRow {
  std::string title;
  std::vector<Figure> pictures;
  std::string scaleLabel;  ///< empty: uncoloured
  double lo = 0.0, hi = 0.0;
  bool magnitude = false;  ///< legend shows 0..hi (white to red)
};

struct Figures {
  std::vector<Figure> spectrum;                     ///< eigenvalue spectrum, cumulative variance
  std::vector<std::pair<std::string, std::vector<Figure>>> evaluation;  ///< definition -> 3 plots
  std::vector<Figure> scatter;                      ///< PCA scores by group
  std::vector<PictureRow> shapes;                   ///< mean and modes
  std::vector<PictureRow> groups;                   ///< group differences on the mean
  std::vector<Figure> correspondence;               ///< correspondence-error histogram and maps
  std::vector<Figure> trendPlot;                    ///< mode-1 score against t with the fitted line
  std::vector<PictureRow> trend;                    ///< shapes on the fitted time trend
};

/// SVG plots into outputDir/options.imageDir.
void makePlots(const AnalysisResults& r, const std::string& outputDir, const ReportOptions& o, Figures& f);
/// PNG pictures of the reconstructed surfaces into outputDir/options.imageDir.
void makePictures(const AnalysisResults& r, const ReconstructedSurfaces& s, const std::string& outputDir,
                  const ReportOptions& o, Figures& f);

}  // namespace pssm::report
