#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "EllipsoidData.h"
#include "pssm/Analyze/AnalyzeParameters.h"
#include "pssm/Common/Exceptions.h"

using namespace pssm;
namespace fs = std::filesystem;

namespace {
fs::path tempDir() {
  const fs::path d = fs::path(testing::TempDir()) / ("pssm-analyze-params-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
fs::path writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}
std::string firstMessage(const ParseError& e) { return e.issues().front().format(); }
}  // namespace

TEST(AnalyzeParameters, ReferenceAnalysisFilesParseUnchanged) {
  // v1.4 torus.analysis.xml (its .wpts inputs are not in the data set: do not check existence).
  const std::string torus = std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks/torus/torus.analysis.xml";
  const Parameters p = parseParameterFile(torus, analyzeParameterTable(), {false});
  const auto files = p.getPathList("point_files");
  ASSERT_EQ(files.size(), 10u);
  EXPECT_EQ(fs::path(files[3]).filename(), "torus.03.wpts");
  EXPECT_EQ(fs::path(files[3]).parent_path(), fs::path(torus).parent_path().lexically_normal());
  const AnalysisSettings s = analysisSettings(p);
  EXPECT_EQ(s.domainsPerShape, 1);
  EXPECT_TRUE(s.groupLabels.empty());
  EXPECT_EQ(s.evaluationPrimary, "standard");
  // v5.2 Testing/sphere/analyze.xml, verbatim.
  const Parameters q = parseParameterText(
      "<point_files>\noutput/sphere10_DT_world.particles\noutput/sphere20_DT_world.particles\n"
      "output/sphere30_DT_world.particles\noutput/sphere40_DT_world.particles\n</point_files>\n",
      "analyze.xml", analyzeParameterTable(), {false});
  EXPECT_EQ(q.getPathList("point_files").size(), 4u);
}

TEST(AnalyzeParameters, CrossChecksNameTheTagAndLine) {
  const std::string xml = "<point_files>a b c d</point_files>\n<domains_per_shape>2</domains_per_shape>\n"
                          "<group_ids>1 2 3</group_ids>\n<evaluation>best</evaluation>\n";
  try {
    parseParameterText(xml, "x.xml", analyzeParameterTable(), {false});
    FAIL();
  } catch (const ParseError& e) {
    std::string all;
    for (const auto& i : e.issues()) all += i.format() + "\n";
    EXPECT_NE(all.find("x.xml:3: 3 group ids for 2 shapes"), std::string::npos) << all;
    EXPECT_NE(all.find("x.xml:4: must be 'standard' or 'reference'"), std::string::npos) << all;
  }
  EXPECT_THROW(parseParameterText("<point_files>a b c</point_files><domains_per_shape>2</domains_per_shape>", "y.xml",
                                  analyzeParameterTable(), {false}),
               ParseError);
  EXPECT_THROW(parseParameterText("<domains_per_shape>1</domains_per_shape>", "z.xml", analyzeParameterTable(), {false}),
               ParseError);  // point_files is required
}

TEST(AnalyzeParameters, CovariatesCsvGivesGroupsAndNumbers) {
  const fs::path d = tempDir();
  const auto files = test::ellipsoidParticleFiles();
  std::string list;
  for (int i = 0; i < 3; ++i) list += files[std::size_t(i)] + "\n";
  std::string csv = "subject,group,age\n";
  for (int i = 0; i < 3; ++i) csv += fs::path(files[std::size_t(i)]).stem().string() + "," + (i ? "p" : "c") + "," +
                                     std::to_string(10 + i) + "\n";
  writeText(d / "cov.csv", "# comment line\n" + csv);
  const fs::path xml = writeText(d / "a.xml", "<point_files>" + list + "</point_files><covariates_file>cov.csv"
                                              "</covariates_file>");
  const AnalysisSettings s = analysisSettings(parseParameterFile(xml.string(), analyzeParameterTable()));
  EXPECT_EQ(s.groupLabels, (std::vector<std::string>{"c", "p", "p"}));
  ASSERT_EQ(s.covariateNames, (std::vector<std::string>{"age"}));
  EXPECT_EQ(s.covariates(2, 0), 12.0);

  // Errors name the CSV and its line.
  writeText(d / "bad.csv", "subject,age\n" + fs::path(files[0]).stem().string() + ",ten\n");
  try {
    readCovariateCsv((d / "bad.csv").string());
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(firstMessage(e).find("bad.csv:2: 'ten' is not a finite number"), std::string::npos) << firstMessage(e);
  }
  writeText(d / "ragged.csv", "a,b\n1\n");
  EXPECT_THROW(readCovariateCsv((d / "ragged.csv").string()), ParseError);
  writeText(d / "wrong.csv", "subject,age\nsomeone,1\nx,2\ny,3\n");
  const fs::path xml2 = writeText(d / "b.xml", "<point_files>" + list + "</point_files><covariates_file>wrong.csv"
                                               "</covariates_file>");
  try {
    analysisSettings(parseParameterFile(xml2.string(), analyzeParameterTable()));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(firstMessage(e).find("names subject 'someone'"), std::string::npos) << firstMessage(e);
  }
  writeText(d / "short.csv", "age\n1\n2\n");
  const fs::path xml3 = writeText(d / "c.xml", "<point_files>" + list + "</point_files><covariates_file>short.csv"
                                               "</covariates_file>");
  EXPECT_THROW(analysisSettings(parseParameterFile(xml3.string(), analyzeParameterTable())), ParseError);
  fs::remove_all(d);
}
