#include "pssm/Analyze/Report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "ReportFigures.h"
#include "pssm/Analyze/PlotSvg.h"
#include "pssm/Analyze/Render.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"

namespace fs = std::filesystem;

namespace pssm {

namespace {

using report::Figure;
using report::Figures;
using report::PictureRow;

std::string g4(double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[40];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string pvalue(double p) {
  if (!std::isfinite(p)) return "n/a";
  char b[40];
  std::snprintf(b, sizeof b, p < 1e-4 ? "%.2e" : "%.4f", p);
  return b;
}

const char* kStyle = R"(body{font-family:Helvetica,Arial,sans-serif;margin:24px auto;max-width:1180px;color:#222;line-height:1.4}
h1{font-size:26px;margin-bottom:4px}h2{font-size:20px;border-bottom:1px solid #ccc;padding-bottom:3px;margin-top:34px}
h3{font-size:16px;margin:18px 0 6px}table{border-collapse:collapse;margin:8px 0;font-size:13px}
td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#f0f0f0}td.l,th.l{text-align:left}
.figs{display:flex;flex-wrap:wrap;gap:12px}figure{margin:0}figcaption{font-size:12px;color:#555;max-width:520px}
.pics figure img{border:1px solid #e0e0e0}.note{color:#555;font-size:13px}
.scale{display:flex;align-items:center;gap:8px;font-size:12px;color:#444;margin:4px 0 8px}
.bar{width:220px;height:12px;border:1px solid #999}nav a{margin-right:14px;font-size:14px}
)";

std::string colourStops(bool magnitude) {
  std::ostringstream o;
  const int n = 9;
  for (int i = 0; i < n; ++i) {
    const double t = magnitude ? double(i) / (n - 1) : -1.0 + 2.0 * i / (n - 1);
    const Eigen::Vector3d c = divergingColour(t);
    char b[64];
    std::snprintf(b, sizeof b, "%srgb(%d,%d,%d)", i ? "," : "", int(c.x() * 255 + 0.5), int(c.y() * 255 + 0.5),
                  int(c.z() * 255 + 0.5));
    o << b;
  }
  return o.str();
}

void figureBlock(std::ostream& h, const std::vector<Figure>& figs, const char* cls = "figs") {
  h << "<div class=\"" << cls << "\">\n";
  for (const Figure& f : figs)
    h << "<figure><img src=\"" << xmlEscape(f.file) << "\" alt=\"" << xmlEscape(f.caption) << "\"/><figcaption>"
      << xmlEscape(f.caption) << "</figcaption></figure>\n";
  h << "</div>\n";
}

void pictureRows(std::ostream& h, const std::vector<PictureRow>& rows) {
  for (const PictureRow& r : rows) {
    h << "<h3>" << xmlEscape(r.title) << "</h3>\n";
    if (!r.scaleLabel.empty())
      h << "<div class=\"scale\"><span>" << g4(r.magnitude ? 0.0 : r.lo) << "</span><div class=\"bar\" style=\"background:linear-gradient(to right,"
        << colourStops(r.magnitude) << ")\"></div><span>" << g4(r.hi) << "</span><span>" << xmlEscape(r.scaleLabel)
        << "</span></div>\n";
    figureBlock(h, r.pictures, "figs pics");
  }
}

void summary(std::ostream& h, const AnalysisResults& r, const ReconstructedSurfaces& s) {
  h << "<h2 id=\"summary\">Summary</h2>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    h << "<tr><th class=\"l\">" << xmlEscape(k) << "</th><td class=\"l\">" << xmlEscape(v) << "</td></tr>\n";
  };
  row("subjects (N)", std::to_string(r.shapes.cols()));
  row("particles per shape (M)", std::to_string(r.particles));
  row("dimensions", std::to_string(r.dims));
  row("domains per shape", std::to_string(r.domainsPerShape));
  row("PCA modes (non-degenerate)", std::to_string(r.eigenvalues.size()));
  if (r.eigenvalues.size() > 0) row("total variance (sum of eigenvalues)", g4(r.eigenvalues.sum()));
  if (!r.groupNames.empty()) {
    std::string g;
    for (const std::string& name : r.groupNames) {
      const long c = std::count(r.groupLabels.begin(), r.groupLabels.end(), name);
      g += (g.empty() ? "" : ", ") + name + " (" + std::to_string(c) + ")";
    }
    row("groups", g);
  } else {
    row("groups", "none given");
  }
  if (!r.covariateNames.empty()) {
    std::string c;
    for (const std::string& n : r.covariateNames) c += (c.empty() ? "" : ", ") + n;
    row("covariates", c);
  }
  if (r.parallelAnalysisModes > 0) row("modes kept by parallel analysis", std::to_string(r.parallelAnalysisModes));
  row("surfaces", s.available ? s.note : "not reconstructed: " + s.note);
  h << "</table>\n";
}

void varianceTable(std::ostream& h, const AnalysisResults& r, const ReportOptions& o, const Figures& f) {
  h << "<h2 id=\"variance\">Variance</h2>\n";
  const Eigen::Index K = r.eigenvalues.size();
  if (K == 0) {
    h << "<p class=\"note\">The shapes do not vary (zero variance): there are no modes.</p>\n";
    return;
  }
  const bool pa = r.parallelAnalysisThreshold.size() == K;
  h << "<table>\n<tr><th>mode</th><th>eigenvalue</th><th>standard deviation</th><th>explained %</th>"
       "<th>cumulative %</th>"
    << (pa ? "<th>parallel-analysis threshold</th>" : "") << "</tr>\n";
  const Eigen::Index rows = std::min<Eigen::Index>(K, o.maxVarianceRows);
  for (Eigen::Index k = 0; k < rows; ++k) {
    h << "<tr><td>" << k + 1 << "</td><td>" << g4(r.eigenvalues(k)) << "</td><td>" << g4(std::sqrt(r.eigenvalues(k)))
      << "</td><td>" << g4(100 * r.explainedVariance(k)) << "</td><td>" << g4(100 * r.cumulativeVariance(k)) << "</td>";
    if (pa) h << "<td>" << g4(r.parallelAnalysisThreshold(k)) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (rows < K) h << "<p class=\"note\">First " << rows << " of " << K << " modes shown.</p>\n";
  figureBlock(h, f.spectrum);
}

void groupTable(std::ostream& h, const AnalysisResults& r, const Figures& f) {
  h << "<h2 id=\"groups\">Groups</h2>\n";
  figureBlock(h, f.scatter);
  if (r.groupComparisons.empty()) {
    h << "<p class=\"note\">" << (r.groupNames.size() < 2 ? "No group comparison: fewer than two groups were given."
                                                          : "No group comparison was computed.")
      << "</p>\n";
    return;
  }
  h << "<h3>Hotelling T² tests on PCA scores</h3>\n<table>\n<tr><th class=\"l\">comparison</th><th>n A</th><th>n B</th>"
       "<th>modes</th><th>T²</th><th>F</th><th>df</th><th>p (F)</th><th>p (permutation)</th><th>p (adjusted, "
    << xmlEscape(r.pairCorrection.empty() ? "none" : r.pairCorrection)
    << ")</th><th>permutations</th><th>particles with FDR p &lt; 0.05</th><th>largest mean difference</th></tr>\n";
  for (const GroupComparison& c : r.groupComparisons) {
    const long sig = c.particlePValuesFdr.size() ? long((c.particlePValuesFdr.array() < 0.05).count()) : 0;
    h << "<tr><td class=\"l\">" << xmlEscape(c.groupB + " vs " + c.groupA) << "</td><td>" << c.countA << "</td><td>"
      << c.countB << "</td><td>" << c.modesUsed << "</td><td>" << g4(c.hotellingT2) << "</td><td>" << g4(c.fStatistic)
      << "</td><td>" << c.fDf1 << ", " << c.fDf2 << "</td><td>" << pvalue(c.fPValue) << "</td><td>"
      << pvalue(c.permutationPValue) << "</td><td>" << pvalue(c.permutationPValueAdjusted) << "</td><td>"
      << c.permutations << "</td><td>" << sig << " of " << c.particlePValuesFdr.size() << "</td><td>"
      << g4(c.differenceMagnitude.size() ? c.differenceMagnitude.maxCoeff() : 0.0) << "</td></tr>\n";
  }
  h << "</table>\n";
  pictureRows(h, f.groups);
}

void correspondenceSection(std::ostream& h, const AnalysisResults& r, const Figures& f) {
  const CorrespondenceErrorResult& c = r.correspondenceError;
  if (!c.available) return;
  h << "<h2 id=\"correspondence\">Correspondence error</h2>\n<p class=\"note\">Against the ground-truth points of "
    << c.shapes << " shapes (" << c.groundTruthPoints
    << " each): per particle, the RMS spread across shapes of the ground-truth parameter it lands on, as a position on "
       "the Procrustes mean of the ground truth, in units of the mean particle spacing there "
       "(docs/algorithms/correspondence-error.md). 0 is perfect correspondence.</p>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    h << "<tr><th class=\"l\">" << xmlEscape(k) << "</th><td>" << xmlEscape(v) << "</td></tr>\n";
  };
  row("median", g4(c.median));
  row("90th percentile", g4(c.p90));
  row("max", g4(c.max));
  row("mean", g4(c.mean));
  row("particles with error >= 0.7", std::to_string((c.error.array() >= 0.7).count()) + " of " +
                                          std::to_string(c.error.size()));
  row("ground truth farther than " + g4(c.coverageSpacings) + " spacings from every particle (mean, worst shape)",
      g4(100 * c.uncoveredFraction.mean()) + " %, " + g4(100 * c.uncoveredFraction.maxCoeff()) + " %");
  row("largest gap (spacings, worst shape)", g4(c.largestGap.maxCoeff()));
  Eigen::Index worst = 0;
  c.shapeError.maxCoeff(&worst);
  row("shape with the largest error", c.subjectNames[std::size_t(worst)] + " (" + g4(c.shapeError(worst)) + ")");
  h << "</table>\n";
  figureBlock(h, f.correspondence);
}

void trendSection(std::ostream& h, const AnalysisResults& r, const Figures& f, const ReconstructedSurfaces& s) {
  const TimeTrendResult& tt = r.timeTrend;
  if (!tt.available) return;
  h << "<h2 id=\"trend\">Time trend: " << xmlEscape(tt.variable) << "</h2>\n<p class=\"note\">Regression of the scores "
       "on the leading "
    << tt.modes << " PCA modes on " << xmlEscape(tt.variable)
    << " (dissertation ch. 3, eq. 6-7; regression.json). p (permutation) = (B+1)/(P+1), B the permutations of "
    << xmlEscape(tt.variable) << " whose F is at least the observed one.</p>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    h << "<tr><th class=\"l\">" << xmlEscape(k) << "</th><td>" << xmlEscape(v) << "</td></tr>\n";
  };
  row("shapes", std::to_string(tt.t.size()));
  row(tt.variable + " range", g4(tt.t.minCoeff()) + " to " + g4(tt.t.maxCoeff()));
  row("modes used", std::to_string(tt.modes) + " (of " + std::to_string(tt.modesRequested) + " requested)");
  row("R²", g4(tt.rSquared));
  row("F (1, " + std::to_string(tt.t.size() - 2) + ")", g4(tt.fStatistic));
  row("p (parametric F)", pvalue(tt.pParametric));
  row("p (permutation)", pvalue(tt.pPermutation));
  row("permutations (exceeding)", std::to_string(tt.permutations) + " (" + std::to_string(tt.exceed) + ")");
  row("permuted F range", g4(tt.nullMin) + " to " + g4(tt.nullMax));
  if (tt.mixedEffects)
    row("mixed effects", std::to_string(tt.subjects.size()) + " subjects (mixed_effects.json)");
  h << "</table>\n";
  figureBlock(h, f.trendPlot);
  if (f.trend.empty())
    h << "<p class=\"note\">No trend pictures: " << xmlEscape(s.available ? "no surfaces" : s.note) << "</p>\n";
  else
    h << "<p class=\"note\">Shapes predicted by the fitted "
      << (tt.mixedEffects ? "mixed-effects model (population trend, then each subject over its own range of "
                          : "regression line (at the smallest, mean and largest ")
      << xmlEscape(tt.variable) << "), coloured by their displacement from the mean shape.</p>\n";
  pictureRows(h, f.trend);
}

void outputsList(std::ostream& h, const std::string& outputDir, const ReportOptions& o) {
  h << "<h2 id=\"outputs\">Output files</h2>\n";
  std::vector<std::pair<std::string, std::uintmax_t>> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(outputDir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string rel = fs::relative(it->path(), outputDir, ec).generic_string();
    if (rel == "report.html" || rel.rfind(o.imageDir + "/", 0) == 0 || rel.find("/.") != std::string::npos ||
        rel[0] == '.')
      continue;
    files.emplace_back(rel, it->file_size(ec));
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    h << "<p class=\"note\">No other files in the output directory.</p>\n";
    return;
  }
  h << "<p class=\"note\">Tables for R/Python (CSV, JSON), particle files and meshes with point-data arrays for "
       "ParaView (.vtk/.vtp).</p>\n<table>\n<tr><th class=\"l\">file</th><th>bytes</th></tr>\n";
  for (const auto& [rel, size] : files)
    h << "<tr><td class=\"l\"><a href=\"" << xmlEscape(rel) << "\">" << xmlEscape(rel) << "</a></td><td>" << size
      << "</td></tr>\n";
  h << "</table>\n";
}

}  // namespace

void writeReport(const AnalysisResults& r, const std::string& outputDir, const ReportOptions& o) {
  if (o.imageDir.empty() || o.imageDir.find("..") != std::string::npos || o.imageDir[0] == '/')
    throw InvalidArgument("report image folder must be a relative name inside the output directory");
  if (o.pictureSize < 16 || o.pictureSize > 4096) throw InvalidArgument("report picture size must be in 16..4096");
  std::error_code ec;
  fs::create_directories(fs::path(outputDir) / o.imageDir, ec);
  if (ec) throw IOError(outputDir + "/" + o.imageDir + ": cannot create directory: " + ec.message());

  ReconstructedSurfaces surfaces;
  if (o.reconstructSurfaces) {
    surfaces = reconstructSurfaces(r, o.reconstruction);
    if (!surfaces.available) log::warning("report: " + surfaces.note);
    if (o.writeMeshes) writeReconstructedSurfaces(surfaces, outputDir, o.reconstruction);
  } else {
    surfaces.note = "disabled";
  }
  Figures f;
  report::makePlots(r, outputDir, o, f);
  report::makePictures(r, surfaces, outputDir, o, f);

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>" << xmlEscape(o.title)
    << "</title>\n<style>\n" << kStyle << "</style>\n</head>\n<body>\n<h1>" << xmlEscape(o.title) << "</h1>\n"
    << "<nav><a href=\"#summary\">Summary</a><a href=\"#variance\">Variance</a><a href=\"#shapes\">Shapes</a>"
       "<a href=\"#evaluation\">Evaluation</a><a href=\"#groups\">Groups</a>"
    << (r.timeTrend.available ? "<a href=\"#trend\">Time trend</a>" : "")
    << (r.correspondenceError.available ? "<a href=\"#correspondence\">Correspondence</a>" : "")
    << "<a href=\"#outputs\">Files</a></nav>\n";
  summary(h, r, surfaces);
  varianceTable(h, r, o, f);
  h << "<h2 id=\"shapes\">Mean shape and modes</h2>\n";
  if (!surfaces.available)
    h << "<p class=\"note\">No pictures: " << xmlEscape(surfaces.note) << "</p>\n";
  else
    h << "<p class=\"note\">Surfaces: " << xmlEscape(surfaces.note)
      << "; warped through the particles by a thin-plate spline. Mode samples are coloured by their displacement "
         "from the mean along the mean surface's outward normal.</p>\n";
  pictureRows(h, f.shapes);
  h << "<h2 id=\"evaluation\">Model evaluation</h2>\n";
  if (f.evaluation.empty()) h << "<p class=\"note\">No evaluation curves (fewer than 3 shapes or no modes).</p>\n";
  for (const auto& [definition, figs] : f.evaluation) {
    h << "<h3>" << xmlEscape(definition) << " definition"
      << (definition == "reference" ? " (the reference system's ShapeEvaluation)" : " (Davies/Styner)") << "</h3>\n";
    figureBlock(h, figs);
  }
  groupTable(h, r, f);
  trendSection(h, r, f, surfaces);
  correspondenceSection(h, r, f);
  outputsList(h, outputDir, o);
  h << "<p class=\"note\">Written by ParticleSSM pssm-analyze.</p>\n</body>\n</html>\n";
  const std::string html = h.str();
  writeFileAtomically((fs::path(outputDir) / "report.html").string(), [&](std::ostream& out) { out << html; });
}

}  // namespace pssm
