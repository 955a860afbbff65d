#include "ReportFigures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <Eigen/Eigenvalues>

#include "pssm/Analyze/PlotSvg.h"
#include "pssm/Analyze/ReconstructionNames.h"
#include "pssm/Analyze/Render.h"
#include "pssm/Common/Exceptions.h"

namespace fs = std::filesystem;

namespace pssm::report {

namespace {

std::vector<double> toStd(const Vector& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

std::vector<double> sequence(Eigen::Index n) {
  std::vector<double> x(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) x[size_t(i)] = double(i + 1);
  return x;
}

Figure plot(const std::string& outputDir, const ReportOptions& o, const std::string& stem, const PlotSpec& spec,
            const std::string& caption) {
  const std::string rel = o.imageDir + "/" + stem + ".svg";
  writePlotSvg((fs::path(outputDir) / rel).string(), spec);
  return {rel, caption};
}

void evaluationPlots(const EvaluationCurves& c, const std::string& outputDir, const ReportOptions& o, Figures& f) {
  if (c.modes.empty()) return;
  std::vector<double> x(c.modes.begin(), c.modes.end());
  const bool ref = c.definition == "reference";
  struct Item {
    const char* name;
    const Vector* v;
    const Vector* se;
    std::string yLabel;
  };
  const Item items[] = {
      {"compactness", &c.compactness, &c.compactnessSe,
       ref ? "cumulative variance fraction" : "cumulative variance (length²)"},
      {"generalization", &c.generalization, &c.generalizationSe,
       ref ? "mean particle distance" : "mean squared particle error"},
      {"specificity", &c.specificity, &c.specificitySe, ref ? "mean particle distance" : "mean squared particle error"}};
  std::vector<Figure> figs;
  for (const Item& it : items) {
    PlotSpec s;
    s.title = std::string(it.name) + " (" + c.definition + ")";
    s.xLabel = "number of modes";
    s.yLabel = it.yLabel;
    s.integerX = true;
    s.includeZeroY = true;
    s.width = 380;  // three side by side
    s.height = 300;
    PlotSeries ser;
    ser.label = "";
    ser.x = x;
    ser.y = toStd(*it.v);
    ser.yError = it.se->size() == it.v->size() ? toStd(*it.se) : std::vector<double>();
    ser.colour = ref ? paletteColour(1) : paletteColour(0);
    s.series.push_back(ser);
    figs.push_back(plot(outputDir, o, std::string("evaluation_") + c.definition + "_" + it.name, s,
                        std::string(it.name) + ", " + c.definition + " definition, error bars: one standard error"));
  }
  f.evaluation.emplace_back(c.definition, figs);
}

// Correspondence error: histogram over particles, and the reference configuration's particle
// positions coloured by error class (2D: as is; 3D: projected on its principal planes).
void correspondencePlots(const CorrespondenceErrorResult& c, const std::string& outputDir, const ReportOptions& o,
                         Figures& f) {
  if (!c.available || c.error.size() == 0) return;
  const double top = std::max(c.max, 1e-12);
  const double width = top <= 2 ? 0.05 : top <= 5 ? 0.1 : std::ceil(top / 40);
  const int bins = std::max(1, int(std::ceil(top / width + 1e-9)));
  std::vector<double> count(static_cast<std::size_t>(bins), 0.0), centre(static_cast<std::size_t>(bins));
  for (Eigen::Index i = 0; i < c.error.size(); ++i)
    count[std::size_t(std::min(bins - 1, int(c.error(i) / width)))] += 1;
  for (int b = 0; b < bins; ++b) centre[std::size_t(b)] = (b + 0.5) * width;
  count.push_back(0.0);  // an empty bin past the last keeps the last bar inside the plot area
  centre.push_back((bins + 0.5) * width);
  PlotSpec h;
  h.title = "Correspondence error per particle";
  h.xLabel = "error (mean particle spacings)";
  h.yLabel = "particles";
  h.includeZeroY = true;
  PlotSeries bars;
  bars.label = "";
  bars.x = centre;
  bars.y = count;
  bars.bars = true;
  h.series.push_back(bars);
  f.correspondence.push_back(plot(outputDir, o, "correspondence_error_histogram", h,
                                  "RMS spread across shapes of the ground-truth parameter each particle lands on"));

  const int D = int(c.meanPositions.cols());
  const Eigen::RowVectorXd centroid = c.meanPositions.colwise().mean();
  const Eigen::MatrixXd X = c.meanPositions.rowwise() - centroid;
  Eigen::MatrixXd axes = Eigen::MatrixXd::Identity(D, D);
  if (D == 3) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(X.transpose() * X);
    for (int a = 0; a < 3; ++a) {  // descending spread, sign: largest component positive
      Eigen::VectorXd v = eig.eigenvectors().col(2 - a);
      Eigen::Index big = 0;
      v.cwiseAbs().maxCoeff(&big);
      axes.col(a) = v(big) < 0 ? Eigen::VectorXd(-v) : v;
    }
  }
  const Eigen::MatrixXd Y = X * axes;
  const double edges[] = {0.1, 0.3, 0.7};
  const char* labels[] = {"< 0.1", "0.1 - 0.3", "0.3 - 0.7", ">= 0.7"};
  const char* colours[] = {"#1a9850", "#91cf60", "#fc8d59", "#d73027"};
  const std::vector<std::pair<int, int>> planes = D == 2 ? std::vector<std::pair<int, int>>{{0, 1}}
                                                         : std::vector<std::pair<int, int>>{{0, 1}, {0, 2}};
  for (const auto& [u, v] : planes) {
    PlotSpec m;
    m.title = D == 2 ? "Error on the reference configuration"
                     : "Error on the reference, principal axes " + std::to_string(u + 1) + "-" + std::to_string(v + 1);
    m.xLabel = D == 2 ? "x" : "axis " + std::to_string(u + 1);
    m.yLabel = D == 2 ? "y" : "axis " + std::to_string(v + 1);
    for (int k = 0; k < 4; ++k) {
      PlotSeries ser;
      ser.label = labels[k];
      ser.colour = colours[k];
      ser.line = false;
      for (Eigen::Index i = 0; i < Y.rows(); ++i) {
        const double e = c.error(i);
        const int cls = e < edges[0] ? 0 : e < edges[1] ? 1 : e < edges[2] ? 2 : 3;
        if (cls != k) continue;
        ser.x.push_back(Y(i, u));
        ser.y.push_back(Y(i, v));
      }
      if (!ser.x.empty()) m.series.push_back(ser);
    }
    f.correspondence.push_back(plot(outputDir, o,
                                    "correspondence_error_map_" + std::to_string(u + 1) + std::to_string(v + 1), m,
                                    "Mean landing positions of the particles on the reference configuration, by error "
                                    "(mean particle spacings)"));
  }
}

void trendPlot(const TimeTrendResult& tt, const std::string& outputDir, const ReportOptions& o, Figures& f) {
  if (!tt.available || tt.scores.cols() < 1) return;
  PlotSpec s;
  s.title = "Mode 1 score against " + tt.variable;
  s.xLabel = tt.variable;
  s.yLabel = "mode 1 score";
  PlotSeries points;
  points.label = "shapes";
  points.line = false;
  points.x = toStd(tt.t);
  points.y = toStd(tt.scores.col(0));
  const double lo = tt.t.minCoeff(), hi = tt.t.maxCoeff();
  PlotSeries line;
  line.label = "least-squares line";
  line.x = {lo, hi};
  line.y = {tt.scoreIntercept(0) + tt.scoreSlope(0) * lo, tt.scoreIntercept(0) + tt.scoreSlope(0) * hi};
  line.colour = paletteColour(1);
  line.markers = false;
  s.series = {points, line};
  f.trendPlot.push_back(plot(outputDir, o, "trend_mode1_score", s,
                             "Score on the first PCA mode of each shape against " + tt.variable +
                                 ", with its least-squares line"));
}

}  // namespace

void makePlots(const AnalysisResults& r, const std::string& outputDir, const ReportOptions& o, Figures& f) {
  trendPlot(r.timeTrend, outputDir, o, f);
  const Eigen::Index K = r.eigenvalues.size();
  if (K > 0) {
    PlotSpec s;
    s.title = "Eigenvalue spectrum";
    s.xLabel = "mode";
    s.yLabel = "eigenvalue (variance)";
    s.integerX = true;
    s.includeZeroY = true;
    PlotSeries bars;
    bars.label = "eigenvalue";
    bars.x = sequence(K);
    bars.y = toStd(r.eigenvalues);
    bars.bars = true;
    s.series.push_back(bars);
    if (r.parallelAnalysisThreshold.size() == K) {
      PlotSeries pa;
      pa.label = "parallel analysis 95%";
      pa.x = sequence(K);
      pa.y = toStd(r.parallelAnalysisThreshold);
      pa.colour = paletteColour(1);
      s.series.push_back(pa);
    }
    f.spectrum.push_back(plot(outputDir, o, "eigenvalue_spectrum", s, "Eigenvalues of the shape covariance"));
    PlotSpec c;
    c.title = "Explained variance";
    c.xLabel = "mode";
    c.yLabel = "fraction of total variance";
    c.integerX = true;
    c.includeZeroY = true;
    PlotSeries cum, each;
    cum.label = "cumulative";
    cum.x = sequence(K);
    cum.y = toStd(r.cumulativeVariance);
    each.label = "per mode";
    each.x = sequence(K);
    each.y = toStd(r.explainedVariance);
    each.colour = paletteColour(2);
    c.series = {cum, each};
    f.spectrum.push_back(plot(outputDir, o, "explained_variance", c, "Explained and cumulative variance"));
  }
  const EvaluationCurves* order[2] = {&r.evaluationStandard, &r.evaluationReference};
  if (r.evaluationPrimary == "reference") std::swap(order[0], order[1]);
  for (const EvaluationCurves* c : order) evaluationPlots(*c, outputDir, o, f);
  correspondencePlots(r.correspondenceError, outputDir, o, f);

  if (K >= 2 && r.scores.rows() == r.shapes.cols() && r.scores.cols() >= 2) {
    PlotSpec s;
    s.title = "PCA scores";
    s.xLabel = "mode 1 score";
    s.yLabel = "mode 2 score";
    const std::vector<std::string> groups = r.groupLabels.empty() ? std::vector<std::string>{""} : r.groupNames;
    for (const std::string& g : groups) {
      PlotSeries ser;
      ser.label = g.empty() ? "subjects" : g;
      ser.line = false;
      for (Eigen::Index n = 0; n < r.scores.rows(); ++n)
        if (g.empty() || r.groupLabels[size_t(n)] == g) {
          ser.x.push_back(r.scores(n, 0));
          ser.y.push_back(r.scores(n, 1));
        }
      s.series.push_back(ser);
    }
    f.scatter.push_back(plot(outputDir, o, "pca_scores", s,
                             r.groupLabels.empty() ? "Scores of the subjects on the first two modes"
                                                   : "Scores on the first two modes, coloured by group"));
  }
}

namespace {

double maxAbs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

Figure picture(const TriangleMesh& mesh, const Eigen::VectorXd& values, const ColourRange& range, const RenderView& view,
               const RenderFraming& framing, const std::string& outputDir, const ReportOptions& o,
               const std::string& stem, const std::string& caption) {
  RenderOptions ro;
  ro.width = ro.height = o.pictureSize;
  const RenderedImage img = renderMesh(mesh, values, range, view, framing, ro);
  const std::string rel = o.imageDir + "/" + stem + "_" + view.name + ".png";
  writePng((fs::path(outputDir) / rel).string(), img);
  return {rel, caption + " (" + view.name + ")"};
}

}  // namespace

void makePictures(const AnalysisResults& r, const ReconstructedSurfaces& s, const std::string& outputDir,
                  const ReportOptions& o, Figures& f) {
  if (!s.available) return;
  const std::vector<RenderView> views = principalViews(s.mean);
  std::vector<const TriangleMesh*> all{&s.mean};
  for (const ModeSurface& m : s.modes) all.push_back(&m.mesh);
  for (const GroupSurface& g : s.groups) all.push_back(&g.mesh);
  for (const TrendSurface& t : s.trend) all.push_back(&t.mesh);
  const RenderFraming framing = framingFor(all);

  PictureRow mean;
  mean.title = "Mean shape";
  for (const RenderView& v : views)
    mean.pictures.push_back(picture(s.mean, Eigen::VectorXd(), ColourRange(), v, framing, outputDir, o, "mean", "mean"));
  f.shapes.push_back(mean);

  const int nModes = std::min<int>(o.maxModesPictured, int(r.eigenvalues.size()));
  for (int k = 0; k < nModes; ++k) {
    // Both samples share one symmetric scale; displacement is along the mean surface's normals.
    std::vector<double> sig = {-o.pictureSigma, o.pictureSigma};
    const std::string key = modeArrayName(k) + "_displacement";
    auto it = s.mean.pointData.find(key);
    if (it == s.mean.pointData.end()) continue;
    PictureRow row;
    char sigmaText[32];
    std::snprintf(sigmaText, sizeof sigmaText, "±%gσ", o.pictureSigma);
    row.title = "Mode " + std::to_string(k + 1) + " at " + sigmaText;
    row.scaleLabel = "displacement along the mean surface normal (outward red, inward blue)";
    double range = 0.0;
    std::vector<TriangleMesh> samples;
    std::vector<Eigen::VectorXd> values;
    for (double sg : sig) {
      TriangleMesh m = s.mean;
      m.pointData.clear();
      m.V = s.mean.V + sg * it->second;  // the warp is linear in the particles
      values.push_back(sg * s.mean.pointData.at(modeArrayName(k) + "_normal_displacement").col(0));
      range = std::max(range, maxAbs(values.back()));
      samples.push_back(std::move(m));
    }
    if (range <= 0) range = 1.0;
    row.lo = -range;
    row.hi = range;
    for (size_t i = 0; i < samples.size(); ++i)
      for (size_t v = 0; v < std::min<size_t>(2, views.size()); ++v) {
        char lab[64];
        std::snprintf(lab, sizeof lab, "mode %d, %+gσ", k + 1, sig[i]);
        row.pictures.push_back(picture(samples[i], values[i], {-range, range}, views[v], framing, outputDir, o,
                                       modeSampleFileStem(k, sig[i]), lab));
      }
    f.shapes.push_back(row);
  }

  if (!s.trend.empty()) {
    // One symmetric colour scale for every trend picture: displacement from the mean along its normals.
    double range = 0.0;
    for (const TrendSurface& ts : s.trend) range = std::max(range, maxAbs(ts.mesh.pointData.at("normal_displacement")));
    if (range <= 0) range = 1.0;
    const std::string scale = "displacement from the mean shape along the mean surface normal (outward red)";
    int subject = -2;
    for (size_t i = 0; i < s.trend.size(); ++i) {
      const TrendSurface& ts = s.trend[i];
      if (ts.subject != subject) {
        PictureRow row;
        row.title = ts.subject >= 0 ? "Subject " + r.timeTrend.subjects[size_t(ts.subject)] + ": its own trend"
                    : r.timeTrend.mixedEffects ? "Population trend (fixed effects of the mixed-effects fit)"
                                               : "Regression line";
        row.scaleLabel = scale;
        row.lo = -range;
        row.hi = range;
        f.trend.push_back(row);
        subject = ts.subject;
      }
      const size_t nViews = ts.subject >= 0 ? 1 : std::min<size_t>(2, views.size());
      for (size_t v = 0; v < nViews; ++v)
        f.trend.back().pictures.push_back(picture(ts.mesh, ts.mesh.pointData.at("normal_displacement").col(0),
                                                  {-range, range}, views[v], framing, outputDir, o,
                                                  "trend_" + std::to_string(i), ts.label));
    }
  }

  for (const GroupComparison& c : r.groupComparisons) {
    const std::string p = comparisonArrayName(c);
    auto nd = s.mean.pointData.find(p + "_normal_displacement");
    if (nd != s.mean.pointData.end()) {
      PictureRow row;
      row.title = c.groupB + " − " + c.groupA + ": mean difference on the mean shape";
      row.scaleLabel = "signed displacement along the normal (" + c.groupB + " outside " + c.groupA + ": red)";
      const double range = std::max(maxAbs(nd->second), 1e-300);
      row.lo = -range;
      row.hi = range;
      for (const RenderView& v : views)
        row.pictures.push_back(picture(s.mean, nd->second.col(0), {-range, range}, v, framing, outputDir, o,
                                       "difference_" + p, "normal displacement " + c.groupB + " − " + c.groupA));
      f.groups.push_back(row);
    }
    auto pv = s.mean.pointData.find(p + "_pvalue_fdr");
    if (pv != s.mean.pointData.end()) {
      PictureRow row;
      row.title = c.groupB + " vs " + c.groupA + ": per-particle significance (FDR-adjusted)";
      row.scaleLabel = "−log10(FDR-adjusted p); 1.3 = p 0.05";
      const Eigen::VectorXd lp = (-pv->second.col(0).array().max(1e-300).log10()).matrix();
      const double hi = std::max(1.3, lp.maxCoeff());
      row.lo = 0.0;
      row.hi = hi;
      row.magnitude = true;
      for (const RenderView& v : views)
        row.pictures.push_back(picture(s.mean, lp, {-hi, hi}, v, framing, outputDir, o, "pvalue_" + p,
                                       "−log10 p (FDR) " + c.groupB + " vs " + c.groupA));
      f.groups.push_back(row);
    }
  }
}

}  // namespace pssm::report
