// SVG plots are well-formed XML with one element per data point and no non-finite numbers.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "pssm/Analyze/PlotSvg.h"
#include "pssm/Common/Exceptions.h"

using namespace pssm;

namespace {

int countElements(const tinyxml2::XMLElement* e, const std::string& name, const std::string& cls) {
  int n = 0;
  for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const char* k = c->Attribute("class");
    if (name == c->Name() && k && cls == k) ++n;
    n += countElements(c, name, cls);
  }
  return n;
}

}  // namespace

TEST(PlotSvg, LinePlotWithErrorBarsIsWellFormedWithEveryPoint) {
  PlotSpec s;
  s.title = "generalization <reference> & more";
  s.xLabel = "modes";
  s.yLabel = "error";
  s.integerX = true;
  PlotSeries a, b;
  a.label = "a";
  for (int i = 1; i <= 7; ++i) {
    a.x.push_back(i);
    a.y.push_back(1.0 / i);
    a.yError.push_back(0.05);
  }
  b.label = "b";
  b.x = {1, 2, 3, 4, 5};
  b.y = {0.5, NAN, 0.3, 0.2, 0.1};  // one non-finite value left out
  b.yError = {0.01, 0.01, 0.0, 0.01, INFINITY};  // zero and non-finite errors draw no bar
  s.series = {a, b};
  const std::string svg = plotToSvg(s);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_STREQ(root->Name(), "svg");
  EXPECT_EQ(countElements(root, "circle", "point"), 7 + 4);
  EXPECT_EQ(countElements(root, "line", "errorbar"), 7 + 2);
  EXPECT_EQ(countElements(root, "polyline", "line"), 2);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  EXPECT_NE(svg.find("generalization &lt;reference&gt; &amp; more"), std::string::npos);
}

TEST(PlotSvg, BarsAndScatter) {
  PlotSpec s;
  PlotSeries bars;
  bars.bars = true;
  bars.x = {1, 2, 3};
  bars.y = {5, 2, 1};
  s.series = {bars};
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(plotToSvg(s).c_str()), tinyxml2::XML_SUCCESS);
  EXPECT_EQ(countElements(doc.RootElement(), "rect", "bar"), 3);
  PlotSpec sc;
  PlotSeries g1, g2;
  g1.line = g2.line = false;
  g1.x = {0, 1};
  g1.y = {0, 1};
  g2.x = {2, 3, 4};
  g2.y = {1, 0, -1};
  sc.series = {g1, g2};
  tinyxml2::XMLDocument d2;
  ASSERT_EQ(d2.Parse(plotToSvg(sc).c_str()), tinyxml2::XML_SUCCESS);
  EXPECT_EQ(countElements(d2.RootElement(), "circle", "point"), 5);
  EXPECT_EQ(countElements(d2.RootElement(), "polyline", "line"), 0);
}

TEST(PlotSvg, EmptyAndConstantDataStillDrawAFrame) {
  PlotSpec s;
  PlotSeries c;
  c.x = {1, 2, 3};
  c.y = {2, 2, 2};
  s.series = {c};
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(plotToSvg(s).c_str()), tinyxml2::XML_SUCCESS);
  PlotSpec e;
  const std::string svg = plotToSvg(e);
  EXPECT_NE(svg.find("no finite data"), std::string::npos);
}

TEST(PlotSvg, MismatchedSeriesIsAnError) {
  PlotSpec s;
  s.title = "t";
  PlotSeries c;
  c.label = "c";
  c.x = {1, 2};
  c.y = {1};
  s.series = {c};
  try {
    plotToSvg(s);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "plot 't': series 'c' has mismatched lengths");
  }
}

TEST(PlotSvg, WritesFile) {
  const std::string path = std::string(PSSM_BINARY_DIR) + "/Testing/AnalyzeReport/plot-test.svg";
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  PlotSpec s;
  PlotSeries c;
  c.x = {1, 2};
  c.y = {3, 4};
  s.series = {c};
  writePlotSvg(path, s);
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS);
}
