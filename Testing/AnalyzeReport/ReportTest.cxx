// The HTML report: well-formed, every referenced file exists, plots and pictures are there,
// degenerate inputs give a report with notes instead of failures.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "ReportTestData.h"
#include "pssm/Analyze/Report.h"
#include "pssm/Analyze/TimeTrend.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/MeshIO.h"

namespace fs = std::filesystem;
using namespace pssm;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void collect(const tinyxml2::XMLElement* e, const char* name, const char* attr, std::vector<std::string>& out) {
  for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == name && c->Attribute(attr)) out.push_back(c->Attribute(attr));
    collect(c, name, attr, out);
  }
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(PSSM_BINARY_DIR) / "Testing" / "AnalyzeReport" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Report, EveryReferencedFileExists) {
  const fs::path dir = freshDir("report-full");
  { std::ofstream(dir / "evaluation_standard.csv") << "modes\n"; }  // an output written before the report
  const AnalysisResults r = reporttest::syntheticEllipsoidResults();
  writeReport(r, dir.string(), ReportOptions());
  const std::string html = slurp(dir / "report.html");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(html.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  std::vector<std::string> imgs, links;
  collect(doc.RootElement(), "img", "src", imgs);
  collect(doc.RootElement(), "a", "href", links);
  // 2 spectrum + 6 evaluation + 1 scatter plots; mean 3 + 3 modes x 4 + difference 3 + p-value 3 pictures.
  EXPECT_EQ(imgs.size(), 9u + 3u + 12u + 6u);
  for (const std::string& s : imgs) {
    EXPECT_EQ(s.rfind("report_files/", 0), 0u) << s;  // relative, inside the image folder
    EXPECT_TRUE(fs::is_regular_file(dir / s)) << s;
    if (s.size() > 4 && s.substr(s.size() - 4) == ".svg") {
      tinyxml2::XMLDocument svg;
      EXPECT_EQ(svg.LoadFile((dir / s).string().c_str()), tinyxml2::XML_SUCCESS) << s;
    }
  }
  for (const std::string& l : links) {
    if (l[0] != '#') {
      EXPECT_TRUE(fs::is_regular_file(dir / l)) << l;
    }
  }
  EXPECT_NE(std::find(links.begin(), links.end(), "evaluation_standard.csv"), links.end());
  EXPECT_NE(std::find(links.begin(), links.end(), "meshes/mean.vtk"), links.end());
  for (const char* bad : {"http:", "https:", "<script", "nan", "inf<"}) EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  EXPECT_NE(html.find("<h1>ParticleSSM shape analysis</h1>"), std::string::npos);
  EXPECT_NE(html.find("patient vs control"), std::string::npos);
  EXPECT_NE(html.find("<td>999</td>"), std::string::npos);  // permutations column
}

TEST(Report, NoGroupsNoMeshesDegenerateStillWritesAReport) {
  const fs::path dir = freshDir("report-degenerate");
  AnalysisResults r = reporttest::syntheticEllipsoidResults(5, 40, false);
  r.dims = 2;  // no surfaces for 2D
  writeReport(r, dir.string(), ReportOptions());
  const std::string html = slurp(dir / "report.html");
  EXPECT_NE(html.find("No pictures: surfaces are reconstructed for 3D particles only"), std::string::npos);
  EXPECT_NE(html.find("fewer than two groups"), std::string::npos);
  // Zero variance: no modes, the report says so.
  AnalysisResults z = reporttest::syntheticEllipsoidResults(5, 40, false);
  z.eigenvalues.resize(0);
  z.explainedVariance.resize(0);
  z.cumulativeVariance.resize(0);
  z.modes.resize(z.mean.size(), 0);
  z.scores.resize(5, 0);
  z.parallelAnalysisThreshold.resize(0);
  const fs::path dz = freshDir("report-zero");
  writeReport(z, dz.string(), ReportOptions());
  EXPECT_NE(slurp(dz / "report.html").find("zero variance"), std::string::npos);
}

TEST(Report, RejectsImageFolderOutsideTheOutput) {
  ReportOptions o;
  o.imageDir = "../elsewhere";
  EXPECT_THROW(writeReport(reporttest::syntheticEllipsoidResults(5, 40, false), freshDir("report-bad").string(), o),
               InvalidArgument);
}

TEST(Report, SeveralComparisonsEachGetARowAndPictures) {
  const fs::path dir = freshDir("report-pairs");
  AnalysisResults r = reporttest::syntheticEllipsoidResults(12, 120, true);
  for (size_t n = 0; n < r.groupLabels.size(); n += 4) r.groupLabels[n] = "third group";
  r.groupNames = {"control", "patient", "third group"};
  GroupComparison c = r.groupComparisons.front();
  c.groupB = "third group";
  c.permutationPValueAdjusted = 0.042;
  r.groupComparisons.push_back(c);
  r.pairCorrection = "fdr_bh";
  writeReport(r, dir.string(), ReportOptions());
  const std::string html = slurp(dir / "report.html");
  EXPECT_NE(html.find("<td class=\"l\">patient vs control</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"l\">third group vs control</td>"), std::string::npos);
  EXPECT_NE(html.find("p (adjusted, fdr_bh)"), std::string::npos);
  EXPECT_NE(html.find("<td>0.0420</td>"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir / "report_files" / "difference_control_vs_third_group_front.png"));
  EXPECT_TRUE(fs::is_regular_file(dir / "meshes" / "group_third_group_mean.vtk"));
  const TriangleMesh mean = readMesh((dir / "meshes" / "mean.vtk").string());
  EXPECT_TRUE(mean.pointData.count("control_vs_third_group_pvalue_fdr"));
}

// The time-trend section: the test's table, the mode-1 score plot with one point per shape and
// the fitted line, and the predicted shapes (regression line; with repeated subjects the
// population trend and each subject's own trend) as pictures that differ along t.
TEST(Report, TimeTrendSectionShowsTheTestThePlotAndThePredictedShapes) {
  for (const bool mixed : {false, true}) {
    const fs::path dir = freshDir(mixed ? "report-trend-mixed" : "report-trend");
    AnalysisResults r = reporttest::syntheticEllipsoidResults(12, 200, false);
    r.outputDir = dir.string();
    AnalysisSettings s;
    s.groups.permutations = 99;
    for (int i = 0; i < 12; ++i) {
      // t follows the first mode's score with a deterministic perturbation
      s.explanatory.push_back(r.scores(i, 0) + 0.3 * std::sin(1.7 * i));
      if (mixed) s.subjectIds.push_back("p" + std::to_string(i % 4));
    }
    s.explanatoryName = "age";
    computeTimeTrend(r, s);
    ASSERT_TRUE(r.timeTrend.available);
    ASSERT_EQ(bool(r.timeTrend.mixedEffects), mixed);
    writeReport(r, dir.string(), ReportOptions());
    const std::string html = slurp(dir / "report.html");
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.Parse(html.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
    EXPECT_NE(html.find("<h2 id=\"trend\">Time trend: age</h2>"), std::string::npos);
    EXPECT_NE(html.find("<a href=\"#trend\">"), std::string::npos);
    EXPECT_NE(html.find(mixed ? "Population trend (fixed effects" : "<h3>Regression line</h3>"), std::string::npos);
    if (mixed) {
      EXPECT_NE(html.find("<h3>Subject p3: its own trend</h3>"), std::string::npos);
    }
    std::vector<std::string> imgs;
    collect(doc.RootElement(), "img", "src", imgs);
    std::vector<std::string> trendPngs;
    for (const auto& i : imgs)
      if (i.find("report_files/trend_") == 0 && i.size() > 4 && i.substr(i.size() - 4) == ".png") trendPngs.push_back(i);
    // line: 3 shapes x 2 views; mixed: + 4 subjects x 2 ends x 1 view
    EXPECT_EQ(trendPngs.size(), mixed ? 14u : 6u);
    for (const auto& p : trendPngs) {
      ASSERT_TRUE(fs::is_regular_file(dir / p)) << p;
      EXPECT_GT(fs::file_size(dir / p), 2000u) << p;
    }
    // the smallest and the largest t give different pictures
    EXPECT_NE(slurp(dir / "report_files/trend_0_front.png"), slurp(dir / "report_files/trend_2_front.png"));
    tinyxml2::XMLDocument svg;
    ASSERT_EQ(svg.LoadFile((dir / "report_files/trend_mode1_score.svg").string().c_str()), tinyxml2::XML_SUCCESS);
    std::vector<std::string> points;
    std::function<void(const tinyxml2::XMLElement*)> walk = [&](const tinyxml2::XMLElement* e) {
      for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        if (std::string(c->Name()) == "circle" && c->Attribute("class") && std::string(c->Attribute("class")) == "point")
          points.push_back("p");
        walk(c);
      }
    };
    walk(svg.RootElement());
    EXPECT_EQ(points.size(), 12u);
  }
}
