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
  std::string csv = "shape,group,age\n";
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
  writeText(d / "bad.csv", "shape,age\n" + fs::path(files[0]).stem().string() + ",ten\n");
  try {
    readCovariateCsv((d / "bad.csv").string());
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(firstMessage(e).find("bad.csv:2: 'ten' is not a finite number"), std::string::npos) << firstMessage(e);
  }
  writeText(d / "ragged.csv", "a,b\n1\n");
  EXPECT_THROW(readCovariateCsv((d / "ragged.csv").string()), ParseError);
  writeText(d / "wrong.csv", "shape,age\nsomeone,1\nx,2\ny,3\n");
  const fs::path xml2 = writeText(d / "b.xml", "<point_files>" + list + "</point_files><covariates_file>wrong.csv"
                                               "</covariates_file>");
  try {
    analysisSettings(parseParameterFile(xml2.string(), analyzeParameterTable()));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(firstMessage(e).find("wrong.csv:2: row 1 names shape 'someone' but shape 1 is"), std::string::npos)
        << firstMessage(e);
  }
  writeText(d / "short.csv", "age\n1\n2\n");
  const fs::path xml3 = writeText(d / "c.xml", "<point_files>" + list + "</point_files><covariates_file>short.csv"
                                               "</covariates_file>");
  EXPECT_THROW(analysisSettings(parseParameterFile(xml3.string(), analyzeParameterTable())), ParseError);
  fs::remove_all(d);
}

// The explanatory variable of the time-trend test: <explanatory_column> of the covariates file
// (with its subject column) or <explanatory_variable>; contradictions and ambiguity are errors.
TEST(AnalyzeParameters, ExplanatoryColumnAndVariable) {
  const fs::path d = tempDir();
  const auto files = test::ellipsoidParticleFiles();
  std::string list;
  for (int i = 0; i < 4; ++i) list += files[std::size_t(i)] + "\n";
  writeText(d / "visits.csv", "subject,group,age,weight\nann,a,1,60\nann,a,2,61\nbob,b,1.5,80\nbob,b,3,82\n");
  const fs::path xml = writeText(d / "t.xml", "<point_files>" + list + "</point_files><covariates_file>visits.csv"
                                              "</covariates_file><explanatory_column>age</explanatory_column>"
                                              "<regression_modes>3</regression_modes>");
  const AnalysisSettings s = analysisSettings(parseParameterFile(xml.string(), analyzeParameterTable()));
  EXPECT_EQ(s.explanatory, (std::vector<double>{1, 2, 1.5, 3}));
  EXPECT_EQ(s.explanatoryName, "age");
  EXPECT_EQ(s.subjectIds, (std::vector<std::string>{"ann", "ann", "bob", "bob"}));
  EXPECT_EQ(s.regressionModes, 3);
  EXPECT_EQ(s.groupLabels, (std::vector<std::string>{"a", "a", "b", "b"}));

  const fs::path ev = writeText(d / "v.xml", "<point_files>" + list + "</point_files>\n<explanatory_variable>0 1 2 3"
                                             "</explanatory_variable>");
  const AnalysisSettings v = analysisSettings(parseParameterFile(ev.string(), analyzeParameterTable()));
  EXPECT_EQ(v.explanatory, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(v.explanatoryName, "explanatory_variable");
  EXPECT_EQ(v.regressionModes, 2);

  auto issuesOf = [&](const std::string& name, const std::string& text) {
    const fs::path x = writeText(d / name, text);
    try {
      analysisSettings(parseParameterFile(x.string(), analyzeParameterTable()));
    } catch (const ParseError& e) {
      std::string all;
      for (const auto& i : e.issues()) all += i.format() + "\n";
      return all;
    }
    return std::string("(no error)");
  };
  std::string all = issuesOf("e1.xml", "<point_files>" + list + "</point_files>\n<explanatory_column>age"
                                       "</explanatory_column>");
  EXPECT_NE(all.find("e1.xml:6: <explanatory_column> is given but <covariates_file> is not"), std::string::npos) << all;
  all = issuesOf("e2.xml", "<point_files>" + list + "</point_files>\n<explanatory_variable>0 1 2</explanatory_variable>");
  EXPECT_NE(all.find("e2.xml:6: <explanatory_variable> has 3 values for 4 shapes in point_files"), std::string::npos)
      << all;
  all = issuesOf("e3.xml", "<point_files>" + list + "</point_files>\n<explanatory_variable>2 2 2 2</explanatory_variable>");
  EXPECT_NE(all.find("e3.xml:6: <explanatory_variable> is constant (all 4 values are 2)"), std::string::npos) << all;
  all = issuesOf("e4.xml", "<point_files>" + list + "</point_files>\n<covariates_file>visits.csv</covariates_file>\n"
                           "<explanatory_column>age</explanatory_column>\n<explanatory_variable>0 1 2 3"
                           "</explanatory_variable>");
  EXPECT_NE(all.find("e4.xml:8: both <explanatory_variable> and <explanatory_column> are given"), std::string::npos)
      << all;
  all = issuesOf("e5.xml", "<point_files>" + list + "</point_files>\n<covariates_file>visits.csv</covariates_file>\n"
                           "<explanatory_column>height</explanatory_column>");
  EXPECT_NE(all.find("visits.csv:1: no numeric column 'height' (numeric columns: age, weight)"), std::string::npos)
      << all;
  writeText(d / "contra.csv", "subject,group,age\nann,a,1\nann,b,2\nbob,b,1\nbob,b,3\n");
  all = issuesOf("e6.xml", "<point_files>" + list + "</point_files>\n<covariates_file>contra.csv</covariates_file>");
  EXPECT_NE(all.find("contra.csv:3: subject 'ann' is in group 'b' here but in group 'a' on line 2"), std::string::npos)
      << all;
  fs::remove_all(d);
}
