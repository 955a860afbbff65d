#pragma once
// Small self-written SVG plots for the analysis report (no plotting library): line plots with
// error bars, bar charts and scatter plots, each series one colour, with axes, ticks, a title
// and a legend. Non-finite values are left out (an SVG never contains "nan").
#include <string>
#include <vector>

namespace pssm {

/// One data series. Every plotted point is one <circle class="point"> (markers) or one
/// <rect class="bar"> (bars); every finite error bar one <line class="errorbar">.
struct PlotSeries {
  std::string label;            ///< shown in the legend (omitted when empty)
  std::vector<double> x;        ///< abscissae
  std::vector<double> y;        ///< ordinates, same length as x
  std::vector<double> yError;   ///< empty, or one half-length per point (drawn as y +- e)
  std::string colour;           ///< CSS colour; empty picks from the palette by series index
  bool line = true;             ///< join the points
  bool markers = true;          ///< draw a circle per point
  bool bars = false;            ///< draw bars from 0 instead of markers/line
};

struct PlotSpec {
  std::string title;
  std::string xLabel;
  std::string yLabel;
  std::vector<PlotSeries> series;
  int width = 560;              ///< pixels
  int height = 340;             ///< pixels
  bool integerX = false;        ///< ticks on the x axis only at integers (mode counts)
  bool includeZeroY = false;    ///< y axis range always contains 0
};

/// Renders the plot to SVG text. Throws InvalidArgument when a series has mismatched lengths.
std::string plotToSvg(const PlotSpec& spec);

/// plotToSvg + atomic write. Throws IOError naming the path.
void writePlotSvg(const std::string& path, const PlotSpec& spec);

/// Colour of series i in the default palette (colour-blind friendly, cycles).
std::string paletteColour(std::size_t i);

/// Escapes &, <, >, " and ' for XML text and attributes.
std::string xmlEscape(const std::string& s);

}  // namespace pssm
