#include "pssm/Analyze/PlotSvg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

std::string paletteColour(std::size_t i) {
  // Okabe-Ito palette without black/yellow (too weak on white).
  static const char* p[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};
  return p[i % (sizeof(p) / sizeof(p[0]))];
}

std::string xmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

namespace {

std::string num(double v) {  // compact coordinates for the SVG
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string tickLabel(double v, double step) {
  if (std::abs(v) < 1e-12 * std::max(1.0, std::abs(step))) v = 0.0;
  char b[32];
  const double a = std::abs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-3)) std::snprintf(b, sizeof b, "%.2g", v);
  else std::snprintf(b, sizeof b, "%g", std::round(v / step * 1e6) / 1e6 * step);
  return b;
}

double niceStep(double range, int targetTicks) {
  if (!(range > 0)) return 1.0;
  const double raw = range / targetTicks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  bool valid() const { return lo <= hi; }
  void pad(bool integer) {
    if (!valid()) { lo = 0; hi = 1; }
    if (hi - lo <= 0) {
      const double d = std::abs(lo) > 0 ? 0.1 * std::abs(lo) : 1.0;
      lo -= d;
      hi += d;
    } else if (!integer) {
      const double d = 0.05 * (hi - lo);
      lo -= d;
      hi += d;
    } else {
      lo -= 0.5;
      hi += 0.5;
    }
  }
};

}  // namespace

std::string plotToSvg(const PlotSpec& spec) {
  Range rx, ry;
  if (spec.includeZeroY) ry.add(0.0);
  for (const PlotSeries& s : spec.series) {
    if (s.x.size() != s.y.size() || (!s.yError.empty() && s.yError.size() != s.y.size()))
      throw InvalidArgument("plot '" + spec.title + "': series '" + s.label + "' has mismatched lengths");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      rx.add(s.x[i]);
      const double e = s.yError.empty() || !std::isfinite(s.yError[i]) ? 0.0 : std::abs(s.yError[i]);
      ry.add(s.y[i] - e);
      ry.add(s.y[i] + e);
      if (s.bars) ry.add(0.0);
    }
  }
  const bool empty = !rx.valid();
  rx.pad(spec.integerX);
  ry.pad(false);
  size_t longest = 0;  // legend goes to the right of the plot area, never over the data
  for (const PlotSeries& s : spec.series) longest = std::max(longest, s.label.size());
  const double left = 70, right = longest > 0 ? 34.0 + 6.5 * double(longest) : 16.0, top = 34, bottom = 50;
  const double pw = spec.width - left - right, ph = spec.height - top - bottom;
  auto X = [&](double v) { return left + (v - rx.lo) / (rx.hi - rx.lo) * pw; };
  auto Y = [&](double v) { return top + ph - (v - ry.lo) / (ry.hi - ry.lo) * ph; };

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << spec.width << "\" height=\"" << spec.height
    << "\" viewBox=\"0 0 " << spec.width << " " << spec.height << "\" font-family=\"Helvetica, Arial, sans-serif\">\n"
    << "<title>" << xmlEscape(spec.title) << "</title>\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << spec.width << "\" height=\"" << spec.height << "\" fill=\"#ffffff\"/>\n"
    << "<text x=\"" << num(left + pw / 2) << "\" y=\"20\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">"
    << xmlEscape(spec.title) << "</text>\n";
  // Grid and ticks.
  o << "<g class=\"axes\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
  const double sx = spec.integerX ? std::max(1.0, std::ceil(niceStep(rx.hi - rx.lo, 8))) : niceStep(rx.hi - rx.lo, 6);
  const double sy = niceStep(ry.hi - ry.lo, 5);
  std::ostringstream labels;
  for (double t = std::ceil(rx.lo / sx) * sx; t <= rx.hi + 1e-9 * sx; t += sx) {
    o << "<line x1=\"" << num(X(t)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(X(t)) << "\" y2=\"" << num(top + ph) << "\"/>\n";
    labels << "<text x=\"" << num(X(t)) << "\" y=\"" << num(top + ph + 16) << "\" text-anchor=\"middle\" font-size=\"11\">"
           << tickLabel(t, sx) << "</text>\n";
  }
  for (double t = std::ceil(ry.lo / sy) * sy; t <= ry.hi + 1e-9 * sy; t += sy) {
    o << "<line x1=\"" << num(left) << "\" y1=\"" << num(Y(t)) << "\" x2=\"" << num(left + pw) << "\" y2=\"" << num(Y(t)) << "\"/>\n";
    labels << "<text x=\"" << num(left - 6) << "\" y=\"" << num(Y(t) + 4) << "\" text-anchor=\"end\" font-size=\"11\">"
           << tickLabel(t, sy) << "</text>\n";
  }
  o << "</g>\n<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\" fill=\"none\" stroke=\"#444444\"/>\n"
    << labels.str()
    << "<text x=\"" << num(left + pw / 2) << "\" y=\"" << spec.height - 10 << "\" text-anchor=\"middle\" font-size=\"12\">"
    << xmlEscape(spec.xLabel) << "</text>\n"
    << "<text transform=\"translate(16," << num(top + ph / 2) << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">"
    << xmlEscape(spec.yLabel) << "</text>\n";
  if (empty)
    o << "<text x=\"" << num(left + pw / 2) << "\" y=\"" << num(top + ph / 2) << "\" text-anchor=\"middle\" font-size=\"13\" fill=\"#888888\">no finite data</text>\n";

  // Data.
  size_t nBars = 0;
  for (const PlotSeries& s : spec.series) nBars += s.bars ? 1 : 0;
  size_t barIndex = 0;
  for (size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    const std::string col = s.colour.empty() ? paletteColour(k) : s.colour;
    o << "<g class=\"series\" data-label=\"" << xmlEscape(s.label) << "\">\n";
    if (s.bars) {
      double minDx = rx.hi - rx.lo;
      for (size_t i = 1; i < s.x.size(); ++i) minDx = std::min(minDx, std::abs(s.x[i] - s.x[i - 1]));
      const double bw = 0.8 * minDx / (rx.hi - rx.lo) * pw / double(nBars);
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        const double x0 = X(s.x[i]) - 0.5 * bw * nBars + bw * barIndex;
        const double y0 = std::min(Y(0.0), Y(s.y[i])), h = std::abs(Y(0.0) - Y(s.y[i]));
        o << "<rect class=\"bar\" x=\"" << num(x0) << "\" y=\"" << num(y0) << "\" width=\"" << num(bw) << "\" height=\""
          << num(h) << "\" fill=\"" << col << "\"/>\n";
      }
      ++barIndex;
    }
    if (s.line && !s.bars) {
      std::string pts;
      for (size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts += num(X(s.x[i])) + "," + num(Y(s.y[i])) + " ";
      if (!pts.empty())
        o << "<polyline class=\"line\" points=\"" << pts << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"2\"/>\n";
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (!s.yError.empty() && std::isfinite(s.yError[i]) && s.yError[i] != 0) {
        const double e = std::abs(s.yError[i]), cx = X(s.x[i]);
        o << "<line class=\"errorbar\" x1=\"" << num(cx) << "\" y1=\"" << num(Y(s.y[i] - e)) << "\" x2=\"" << num(cx)
          << "\" y2=\"" << num(Y(s.y[i] + e)) << "\" stroke=\"" << col << "\" stroke-width=\"1.2\"/>\n";
        for (double yy : {s.y[i] - e, s.y[i] + e})
          o << "<line x1=\"" << num(cx - 3) << "\" y1=\"" << num(Y(yy)) << "\" x2=\"" << num(cx + 3) << "\" y2=\""
            << num(Y(yy)) << "\" stroke=\"" << col << "\" stroke-width=\"1.2\"/>\n";
      }
      if (s.markers && !s.bars)
        o << "<circle class=\"point\" cx=\"" << num(X(s.x[i])) << "\" cy=\"" << num(Y(s.y[i])) << "\" r=\""
          << (s.line ? "2.8" : "4") << "\" fill=\"" << col << "\"" << (s.line ? "" : " fill-opacity=\"0.8\" stroke=\"#ffffff\"")
          << "/>\n";
    }
    o << "</g>\n";
  }
  // Legend (right of the plot area).
  double ly = top + 10;
  for (size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    if (s.label.empty()) continue;
    const std::string col = s.colour.empty() ? paletteColour(k) : s.colour;
    const double lx = left + pw + 10;
    o << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly - 9) << "\" width=\"12\" height=\"10\" fill=\"" << col << "\"/>\n"
      << "<text x=\"" << num(lx + 18) << "\" y=\"" << num(ly) << "\" font-size=\"11\">" << xmlEscape(s.label) << "</text>\n";
    ly += 16;
  }
  o << "</svg>\n";
  return o.str();
}

void writePlotSvg(const std::string& path, const PlotSpec& spec) {
  const std::string svg = plotToSvg(spec);
  writeFileAtomically(path, [&](std::ostream& out) { out << svg; });
}

}  // namespace pssm
