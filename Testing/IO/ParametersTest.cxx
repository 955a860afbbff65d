// Parameter tables and the strict XML reader: every error class names file and line, all
// problems of a file are reported together, and resolved parameters read back identical.
#include <sys/stat.h>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <random>
#include <cstring>
#include <filesystem>
#include <locale>

#include <gtest/gtest.h>

#include "TempDir.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/Parameters.h"

namespace pssm {

using test::TempDir;

namespace {

// A table shaped like an optimizer stage: one tag of every type.
const ParameterTable& demoTable() {
  static const ParameterTable table = [] {
    ParameterTable t("demo", "A stage used by the parser tests.");
    t.add("domains_per_shape", ParamType::Int, "1", "Domains per shape.").atLeast(1);
    t.addNoDefault("number_of_particles", ParamType::IntList, "Particles per domain.").requiredTag().atLeast(1);
    t.add("optimization_iterations", ParamType::Int, "2000", "Iterations.").atLeast(0);
    t.add("relative_weighting", ParamType::Double, "1.0", "Weight.").range(0, 1e6);
    t.add("procrustes_scaling", ParamType::Bool, "1", "Scale in Procrustes.");
    t.add("domain_type", ParamType::String, "image", "image or mesh.");
    t.add("output_dir", ParamType::Path, "output", "Output folder.");
    t.add("inputs", ParamType::PathList, "", "Input files.").input();
    t.add("use_normals", ParamType::BoolList, "", "Per domain.");
    t.add("attribute_scales", ParamType::DoubleList, "", "Scales.");
    t.add("names", ParamType::StringList, "", "Labels.");
    t.addIgnored("narrow_band", ParamType::Double, "Narrow band of the reference system.");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const auto n = p.getIntList("number_of_particles");
      if (int(n.size()) != p.getInt("domains_per_shape"))
        issues.push_back(p.issue("number_of_particles", "tag <number_of_particles> has " + std::to_string(n.size()) +
                                                            " values but <domains_per_shape> is " +
                                                            std::to_string(p.getInt("domains_per_shape"))));
    });
    return t;
  }();
  return table;
}

ParseOptions noFiles() {
  ParseOptions o;
  o.checkInputFiles = false;
  return o;
}

// Parse and return the error; fails the test when parsing succeeds.
ParseError parseFails(const std::string& text, const ParseOptions& options = noFiles(),
                      const std::string& name = "/cfg/bad.xml") {
  try {
    parseParameterText(text, name, demoTable(), options);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ParseError for:\n" << text;
  return ParseError("", 0, "", "no error");
}

const std::string kHeader = "<?xml version=\"1.0\" ?>\n";

}  // namespace

// ---- accepted layouts -------------------------------------------------------------------

TEST(Parameters, ReferenceLayoutWithoutRootElement) {
  const std::string xml = kHeader +
                          "<!-- a comment -->\n"
                          "<number_of_particles> 32 </number_of_particles>\n"
                          "<relative_weighting>0.25</relative_weighting>\n"
                          "<procrustes_scaling> 0 </procrustes_scaling>\n"
                          "<output_dir>\nresults\n</output_dir>\n"
                          "<inputs>\n  a.nrrd\n  b.nrrd\n</inputs>\n"
                          "<attribute_scales> 1.0\n 2.5e-1 -3 </attribute_scales>\n";
  Parameters p = parseParameterText(xml, "/cfg/run.xml", demoTable(), noFiles());
  EXPECT_EQ(p.getIntList("number_of_particles"), std::vector<int>{32});
  EXPECT_EQ(p.line("number_of_particles"), 3);
  EXPECT_TRUE(p.given("number_of_particles"));
  EXPECT_DOUBLE_EQ(p.getDouble("relative_weighting"), 0.25);
  EXPECT_FALSE(p.getBool("procrustes_scaling"));
  EXPECT_EQ(p.getPath("output_dir"), "/cfg/results");
  EXPECT_EQ(p.getPathList("inputs"), (std::vector<std::string>{"/cfg/a.nrrd", "/cfg/b.nrrd"}));
  EXPECT_EQ(p.getDoubleList("attribute_scales"), (std::vector<double>{1.0, 0.25, -3.0}));
  // defaults
  EXPECT_FALSE(p.given("optimization_iterations"));
  EXPECT_EQ(p.getInt("optimization_iterations"), 2000);
  EXPECT_EQ(p.line("optimization_iterations"), 0);
  EXPECT_EQ(p.getString("domain_type"), "image");
  EXPECT_TRUE(p.getStringList("names").empty());
  EXPECT_FALSE(p.has("narrow_band"));
}

TEST(Parameters, HeaderIsOptionalAndEncodingAccepted) {
  Parameters a = parseParameterText("<number_of_particles>8</number_of_particles>", "a.xml", demoTable(), noFiles());
  EXPECT_EQ(a.getIntList("number_of_particles"), std::vector<int>{8});
  Parameters b = parseParameterText("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<number_of_particles>9</number_of_particles>",
                                    "b.xml", demoTable(), noFiles());
  EXPECT_EQ(b.getIntList("number_of_particles"), std::vector<int>{9});
}

TEST(Parameters, SameTagsUnderOneRootElement) {
  const std::string xml = kHeader +
                          "<parameters>\n"
                          "  <number_of_particles>16 16</number_of_particles>\n"
                          "  <domains_per_shape>2</domains_per_shape>\n"
                          "</parameters>\n";
  Parameters p = parseParameterText(xml, "root.xml", demoTable(), noFiles());
  EXPECT_EQ(p.getIntList("number_of_particles"), (std::vector<int>{16, 16}));
  EXPECT_EQ(p.getInt("domains_per_shape"), 2);
  EXPECT_EQ(p.line("domains_per_shape"), 4);
}

TEST(Parameters, CommentInsideAListDoesNotCutIt) {
  const std::string xml = "<number_of_particles>4</number_of_particles>\n"
                          "<inputs>\na.nrrd\n<!-- b is the second -->\nb.nrrd\n</inputs>\n";
  Parameters p = parseParameterText(xml, "c.xml", demoTable(), noFiles());
  EXPECT_EQ(p.getStringList("inputs"), (std::vector<std::string>{"a.nrrd", "b.nrrd"}));
}

TEST(Parameters, BooleansAcceptZeroOneAndWords) {
  for (auto [text, value] : {std::pair{"1", true}, {"0", false}, {"true", true}, {"False", false}}) {
    Parameters p = parseParameterText(std::string("<number_of_particles>1</number_of_particles><procrustes_scaling>") +
                                          text + "</procrustes_scaling>",
                                      "b.xml", demoTable(), noFiles());
    EXPECT_EQ(p.getBool("procrustes_scaling"), value) << text;
  }
}

// ---- every error class: file, line, tag named ----------------------------------------------

TEST(ParametersErrors, MalformedXmlNamesLine) {
  ParseError e = parseFails(kHeader + "<number_of_particles>32</number_of_particles>\n"
                                      "<optimization_iterations>10</optimization_iteration>\n");
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_EQ(e.file(), "/cfg/bad.xml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:3: malformed XML: closing tag does not match the open tag");
}

TEST(ParametersErrors, UnclosedTagIsMalformed) {
  ParseError e = parseFails("<number_of_particles>32</number_of_particles>\n<inputs>\na.nrrd\n");
  EXPECT_NE(std::string(e.what()).find("/cfg/bad.xml:"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("malformed XML"), std::string::npos);
  EXPECT_GE(e.line(), 2);
}

TEST(ParametersErrors, UnknownTagSuggestsNearestTag) {
  ParseError e = parseFails("<number_of_particles>32</number_of_particles>\n<optimisation_iterations>5</optimisation_iterations>\n");
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_EQ(e.key(), "optimisation_iterations");
  EXPECT_STREQ(e.what(),
               "/cfg/bad.xml:2: unknown tag <optimisation_iterations> (did you mean <optimization_iterations>?)");
}

TEST(ParametersErrors, UnknownTagFarFromEverythingHasNoSuggestion) {
  ParseError e = parseFails("<number_of_particles>32</number_of_particles>\n<zzz>5</zzz>\n");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:2: unknown tag <zzz>");
}

TEST(ParametersErrors, IntegerRejectsFractionAndWords) {
  for (const char* bad : {"1.5", "abc", "12abc", "1e3", "", "0x10", "+-3"}) {
    ParseError e = parseFails(std::string("<number_of_particles>32</number_of_particles>\n"
                                          "<optimization_iterations>") + bad + "</optimization_iterations>\n");
    ASSERT_EQ(e.issues().size(), 1u) << bad;
    EXPECT_EQ(e.line(), 2) << bad;
    EXPECT_EQ(e.key(), "optimization_iterations");
    const std::string expected = *bad ? std::string("tag <optimization_iterations> expects an integer, got '") + bad + "'"
                                      : "tag <optimization_iterations> expects an integer, got nothing";
    EXPECT_EQ(e.issues()[0].message, expected) << bad;
  }
}

TEST(ParametersErrors, IntegerListRejectsFraction) {
  ParseError e = parseFails("<domains_per_shape>2</domains_per_shape>\n<number_of_particles>32 1.5</number_of_particles>\n");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:2: tag <number_of_particles> expects integers, got '1.5'");
}

TEST(ParametersErrors, FlagRejectsYes) {
  ParseError e = parseFails("<number_of_particles>32</number_of_particles>\n<procrustes_scaling>yes</procrustes_scaling>\n");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:2: tag <procrustes_scaling> expects a 0/1 flag, got 'yes'");
  ParseError l = parseFails("<number_of_particles>32</number_of_particles>\n\n<use_normals>1 2</use_normals>\n");
  EXPECT_STREQ(l.what(), "/cfg/bad.xml:3: tag <use_normals> expects 0/1 flags, got '2'");
}

TEST(ParametersErrors, ScalarGivenTwoValues) {
  ParseError e = parseFails("<number_of_particles>32</number_of_particles>\n<relative_weighting>1 2</relative_weighting>\n");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:2: tag <relative_weighting> expects one number, got '1 2'");
}

TEST(ParametersErrors, OutOfRange) {
  ParseError neg = parseFails("<number_of_particles>-5</number_of_particles>\n");
  EXPECT_STREQ(neg.what(), "/cfg/bad.xml:1: tag <number_of_particles> value -5 is out of range (must be >= 1)");
  ParseError it = parseFails("<number_of_particles>5</number_of_particles>\n<optimization_iterations>-1</optimization_iterations>");
  EXPECT_STREQ(it.what(), "/cfg/bad.xml:2: tag <optimization_iterations> value -1 is out of range (must be >= 0)");
  ParseError w = parseFails("<number_of_particles>5</number_of_particles>\n<relative_weighting>2e6</relative_weighting>");
  EXPECT_STREQ(w.what(), "/cfg/bad.xml:2: tag <relative_weighting> value 2000000 is out of range (must be [0, 1000000])");
}

TEST(ParametersErrors, DuplicatedTagNamesBothLines) {
  ParseError e = parseFails("<number_of_particles>5</number_of_particles>\n<domain_type>mesh</domain_type>\n"
                            "<domain_type>image</domain_type>\n");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:3: duplicated tag <domain_type> (first given on line 2)");
}

TEST(ParametersErrors, DuplicateOfABadTagStillNamesTheFirstLine) {
  ParseError e = parseFails("<number_of_particles>x</number_of_particles>\n<number_of_particles>4</number_of_particles>\n");
  ASSERT_EQ(e.issues().size(), 2u);
  EXPECT_EQ(e.issues()[1].format(), "/cfg/bad.xml:2: duplicated tag <number_of_particles> (first given on line 1)");
}

TEST(ParametersErrors, MissingRequiredTagPointsAtEndOfFile) {
  ParseError e = parseFails(kHeader + "<domain_type>mesh</domain_type>\n<!-- end -->\n");
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_EQ(e.key(), "number_of_particles");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:3: missing required tag <number_of_particles>");
}

TEST(ParametersErrors, ListLengthMismatchFromCrossCheck) {
  ParseError e = parseFails("<domains_per_shape>2</domains_per_shape>\n<number_of_particles>32</number_of_particles>\n");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:2: tag <number_of_particles> has 1 values but <domains_per_shape> is 2");
}

TEST(ParametersErrors, MissingInputFile) {
  TempDir dir;
  dir.write("a.nrrd", "x");
  const std::string file = dir.write("run.xml", "<number_of_particles>4</number_of_particles>\n"
                                                "<inputs>\na.nrrd\nmissing.nrrd\n</inputs>\n");
  try {
    parseParameterFile(file, demoTable());
    FAIL() << "missing input accepted";
  } catch (const ParseError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "inputs");
    EXPECT_EQ(e.issues()[0].format(),
              file + ":2: tag <inputs>: input file '" + dir.file("missing.nrrd") + "' does not exist");
  }
  // the same file is fine when input files are not checked
  EXPECT_NO_THROW(parseParameterFile(file, demoTable(), noFiles()));
}

TEST(ParametersErrors, TextOutsideTagsAttributesAndNesting) {
  ParseError e = parseFails("<number_of_particles>4</number_of_particles>\nstray words\n"
                            "<domain_type kind=\"x\">mesh</domain_type>\n"
                            "<inputs><file>a</file></inputs>\n");
  ASSERT_EQ(e.issues().size(), 3u) << e.what();
  EXPECT_EQ(e.issues()[0].format(), "/cfg/bad.xml:2: text outside any tag: 'stray words'");
  EXPECT_EQ(e.issues()[1].format(),
            "/cfg/bad.xml:3: tag <domain_type> has attribute 'kind'; parameter tags take no attributes");
  EXPECT_EQ(e.issues()[2].format(), "/cfg/bad.xml:4: tag <inputs> must hold text, not nested elements");
}

TEST(ParametersErrors, AllProblemsOfAFileReportedTogether) {
  const std::string xml = kHeader +                                            // 1
                          "<domains_per_shape>0</domains_per_shape>\n"         // 2 out of range
                          "<optimization_iterations>1.5</optimization_iterations>\n"  // 3 wrong type
                          "<procrustes_scaling>yes</procrustes_scaling>\n"    // 4 wrong flag
                          "<numbr_of_particles>3</numbr_of_particles>\n"      // 5 unknown
                          "<domain_type>a</domain_type>\n"                    // 6
                          "<domain_type>b</domain_type>\n";                   // 7 duplicate; 7: missing required
  ParseError e = parseFails(xml);
  ASSERT_EQ(e.issues().size(), 6u) << e.what();
  std::vector<int> lines;
  std::vector<std::string> keys;
  for (const auto& i : e.issues()) {
    lines.push_back(i.line);
    keys.push_back(i.key);
    EXPECT_EQ(i.file, "/cfg/bad.xml");
  }
  EXPECT_EQ(lines, (std::vector<int>{2, 3, 4, 5, 7, 7}));
  EXPECT_EQ(keys, (std::vector<std::string>{"domains_per_shape", "optimization_iterations", "procrustes_scaling",
                                            "numbr_of_particles", "domain_type", "number_of_particles"}));
  // the message carries one line per problem
  EXPECT_EQ(std::count(e.what(), e.what() + std::strlen(e.what()), '\n'), 5);
}

TEST(ParametersErrors, MissingOrDirectoryParameterFileIsIOError) {
  TempDir dir;
  EXPECT_THROW(parseParameterFile(dir.file("nope.xml"), demoTable()), IOError);
  EXPECT_THROW(parseParameterFile(dir.path(), demoTable()), IOError);
}

TEST(ParametersErrors, EmptyFileIsMalformed) {
  ParseError e = parseFails("");
  EXPECT_NE(std::string(e.what()).find("malformed XML: the file holds no XML elements"), std::string::npos);
}

// ---- tags accepted but not acted on -------------------------------------------------------------

TEST(Parameters, IgnoredReferenceTagWarnsNamingIt) {
  ScopedLogCapture cap(LogLevel::Warning);
  Parameters p = parseParameterText("<number_of_particles>4</number_of_particles>\n<narrow_band>4.0</narrow_band>\n",
                                    "/cfg/n.xml", demoTable(), noFiles());
  EXPECT_EQ(cap.text(),
            "[warning] /cfg/n.xml:2: tag <narrow_band> is accepted for compatibility but ParticleSSM does not act on it "
            "yet\n");
  EXPECT_DOUBLE_EQ(p.getDouble("narrow_band"), 4.0);
}

TEST(Parameters, NoWarningWhenIgnoredTagAbsent) {
  ScopedLogCapture cap(LogLevel::Debug);
  parseParameterText("<number_of_particles>4</number_of_particles>", "n.xml", demoTable(), noFiles());
  EXPECT_EQ(cap.text(), "");
}

// ---- locale independence and strict numbers ----------------------------------------------------------

TEST(Parameters, DecimalCommaRejected) {
  ParseError e = parseFails("<number_of_particles>4</number_of_particles>\n<relative_weighting>1,5</relative_weighting>");
  EXPECT_STREQ(e.what(), "/cfg/bad.xml:2: tag <relative_weighting> expects a number, got '1,5'");
}

TEST(Parameters, NumbersIgnoreTheProcessLocale) {
  struct GermanNumbers : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
    char do_thousands_sep() const override { return '.'; }
    std::string do_grouping() const override { return "\3"; }
  };
  std::locale previous = std::locale::global(std::locale(std::locale::classic(), new GermanNumbers));
  // de_DE may not be installed; when it is, the C library's LC_NUMERIC is switched too.
  const bool cLocale = std::setlocale(LC_NUMERIC, "de_DE.UTF-8") || std::setlocale(LC_NUMERIC, "de_DE");
  Parameters p = parseParameterText("<number_of_particles>1024</number_of_particles>\n"
                                    "<relative_weighting>1.5</relative_weighting>",
                                    "l.xml", demoTable(), noFiles());
  const std::string xml = p.toXml();
  std::setlocale(LC_NUMERIC, "C");
  std::locale::global(previous);
  EXPECT_DOUBLE_EQ(p.getDouble("relative_weighting"), 1.5);
  EXPECT_EQ(p.getIntList("number_of_particles"), std::vector<int>{1024});
  EXPECT_NE(xml.find("<relative_weighting>1.5</relative_weighting>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<number_of_particles>1024</number_of_particles>"), std::string::npos) << xml;
  if (!cLocale) std::cout << "[ note ] de_DE C locale not installed; checked the C++ global locale only\n";
}

TEST(StrictNumbers, Integers) {
  long long v = 0;
  EXPECT_TRUE(parseIntStrict("42", v));
  EXPECT_EQ(v, 42);
  EXPECT_TRUE(parseIntStrict("-7", v));
  EXPECT_EQ(v, -7);
  EXPECT_TRUE(parseIntStrict("+7", v));
  EXPECT_EQ(v, 7);
  for (const char* bad : {"", " 1", "1 ", "1.0", "1e2", "0x1f", "+-1", "++1", "+", "-", "1,000", "99999999999999999999"})
    EXPECT_FALSE(parseIntStrict(bad, v)) << "'" << bad << "'";
}

TEST(StrictNumbers, Doubles) {
  double v = 0;
  EXPECT_TRUE(parseDoubleStrict("2.5e-3", v));
  EXPECT_EQ(v, 2.5e-3);
  EXPECT_TRUE(parseDoubleStrict(".5", v));
  EXPECT_EQ(v, 0.5);
  EXPECT_TRUE(parseDoubleStrict("+1", v));
  EXPECT_EQ(v, 1.0);
  EXPECT_TRUE(parseDoubleStrict("-0", v));
  EXPECT_TRUE(std::signbit(v));
  for (const char* bad : {"", "1,5", "nan", "inf", "-inf", "1e999", "1.5x", " 1", "0x1p3", "+-1", "e5"})
    EXPECT_FALSE(parseDoubleStrict(bad, v)) << "'" << bad << "'";
}

TEST(StrictNumbers, FormatDoubleRoundTripsBitwise) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (!std::isfinite(d)) continue;
    double back = 0, back17 = 0;
    ASSERT_TRUE(parseDoubleStrict(formatDouble(d), back)) << formatDouble(d);
    ASSERT_TRUE(parseDoubleStrict(formatDouble17(d), back17));
    EXPECT_EQ(std::memcmp(&d, &back, sizeof d), 0) << formatDouble(d);
    EXPECT_EQ(std::memcmp(&d, &back17, sizeof d), 0) << formatDouble17(d);
  }
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(1000.0), "1000");
}

// ---- programmatic overrides -------------------------------------------------------------------------

TEST(Parameters, SetChecksValuesAndSuggests) {
  Parameters p(demoTable());
  p.set("optimization_iterations", "12");
  EXPECT_EQ(p.getInt("optimization_iterations"), 12);
  EXPECT_TRUE(p.given("optimization_iterations"));
  try {
    p.set("optimization_iterations", "1.5");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "tag <optimization_iterations> expects an integer, got '1.5'");
  }
  try {
    p.set("number_of_particle", "3");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "unknown parameter 'number_of_particle' (did you mean 'number_of_particles'?)");
  }
  EXPECT_THROW(p.getInt("no_such_key"), InvalidArgument);
  EXPECT_THROW(p.getIntList("number_of_particles"), InvalidArgument);  // no default, not given
}

TEST(ParameterTable, DefinitionErrorsAndNearestKey) {
  ParameterTable t("t", "d");
  t.add("pad", ParamType::Int, "0", "Padding.");
  t.add("blur_sigma", ParamType::Double, "1", "Sigma.");
  EXPECT_THROW(t.add("pad", ParamType::Int, "1", "again"), InvalidArgument);
  EXPECT_EQ(t.nearestKey("blur_sigmaa"), "blur_sigma");
  EXPECT_EQ(t.nearestKey("pda"), "pad");
  EXPECT_EQ(t.nearestKey("abc"), "");  // 3 edits from "pad": a rewrite, not a typo
  EXPECT_EQ(t.nearestKey("antialias_iterations"), "");
}

TEST(ParameterTable, MarkdownListsEveryTagWithDefaultAndRange) {
  const std::string md = demoTable().markdown();
  EXPECT_NE(md.find("# Parameters: demo"), std::string::npos);
  EXPECT_NE(md.find("| `optimization_iterations` | integer | `2000` | ≥ 0 |  | Iterations. |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `number_of_particles` | list of integers | — | ≥ 1 | yes | Particles per domain. |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| `relative_weighting` | number | `1.0` | [0, 1000000] |"), std::string::npos);
  EXPECT_NE(md.find("*Accepted for compatibility with the reference system; not acted on (warns).*"),
            std::string::npos);
  for (const auto& s : demoTable().specs()) EXPECT_NE(md.find("| `" + s.key + "` |"), std::string::npos) << s.key;
}

// ---- round trip ---------------------------------------------------------------------------------------

namespace {
// Every value of every key, typed, as text that distinguishes bitwise-different doubles.
std::map<std::string, std::string> typedValues(const Parameters& p) {
  std::map<std::string, std::string> out;
  for (const auto& s : p.table().specs()) {
    if (!p.has(s.key)) {
      out[s.key] = "<none>";
      continue;
    }
    std::string v;
    switch (s.type) {
      case ParamType::Int: v = std::to_string(p.getInt(s.key)); break;
      case ParamType::Double: v = formatDouble(p.getDouble(s.key)); break;
      case ParamType::Bool: v = p.getBool(s.key) ? "1" : "0"; break;
      case ParamType::String: v = p.getString(s.key); break;
      case ParamType::Path: v = p.getPath(s.key); break;
      case ParamType::IntList: for (int x : p.getIntList(s.key)) v += std::to_string(x) + ","; break;
      case ParamType::DoubleList: for (double x : p.getDoubleList(s.key)) v += formatDouble(x) + ","; break;
      case ParamType::BoolList: for (bool x : p.getBoolList(s.key)) v += x ? "1," : "0,"; break;
      case ParamType::StringList: for (const auto& x : p.getStringList(s.key)) v += x + ","; break;
      case ParamType::PathList: for (const auto& x : p.getPathList(s.key)) v += x + ","; break;
    }
    out[s.key] = v;
  }
  return out;
}
}  // namespace

TEST(Parameters, DumpReadsBackIdenticalForEveryKey) {
  TempDir dir;
  dir.write("a.nrrd", "x");
  const std::string file = dir.write("run.xml", kHeader +
                                                    "<domains_per_shape>2</domains_per_shape>\n"
                                                    "<number_of_particles>32 64</number_of_particles>\n"
                                                    "<relative_weighting>0.1</relative_weighting>\n"
                                                    "<procrustes_scaling>false</procrustes_scaling>\n"
                                                    "<domain_type>mesh &amp; more</domain_type>\n"
                                                    "<output_dir>out/sub/..</output_dir>\n"
                                                    "<inputs>a.nrrd ./a.nrrd</inputs>\n"
                                                    "<use_normals>1 0</use_normals>\n"
                                                    "<attribute_scales>0.30000000000000004 1e-300 -2.5</attribute_scales>\n"
                                                    "<names>left right</names>\n"
                                                    "<narrow_band>4</narrow_band>\n");
  ScopedLogCapture quiet;
  Parameters p = parseParameterFile(file, demoTable());
  // read the dump from another folder: resolved paths must not depend on where it lives
  std::filesystem::create_directories(dir.file("elsewhere"));
  const std::string dumped = dir.write("elsewhere/dump.xml", p.toXml());
  Parameters q = parseParameterFile(dumped, demoTable());
  const auto a = typedValues(p), b = typedValues(q);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.size(), demoTable().specs().size());
  EXPECT_EQ(a.at("output_dir"), dir.file("out"));
  EXPECT_EQ(a.at("domain_type"), "mesh & more");
  EXPECT_EQ(a.at("attribute_scales"), "0.30000000000000004,1e-300,-2.5,");
  // and the dump of the dump is the same text
  EXPECT_EQ(q.toXml(), p.toXml());
}

TEST(Parameters, DumpOfDefaultsReadsBack) {
  Parameters p(demoTable());
  p.set("number_of_particles", "5");
  Parameters q = parseParameterText(p.toXml(), "/x/d.xml", demoTable(), noFiles());
  EXPECT_EQ(typedValues(p), typedValues(q));
}

// ---- issue 15: unbounded reads, limits ---------------------------------------------------------

std::string readFails(const std::string& path) {
  try {
    parseParameterFile(path, demoTable());
  } catch (const IOError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

TEST(Parameters, FilesThatAreNotRegularAreRefusedBeforeReading) {
  TempDir dir;
  EXPECT_EQ(readFails("/dev/zero"), "/dev/zero: parameter file is not a regular file (a device)");
  EXPECT_EQ(readFails("/dev/urandom"), "/dev/urandom: parameter file is not a regular file (a device)");
  ASSERT_EQ(::mkfifo(dir.file("p.xml").c_str(), 0600), 0);  // reading it would block forever
  EXPECT_EQ(readFails(dir.file("p.xml")), dir.file("p.xml") + ": parameter file is not a regular file (a FIFO)");
  std::filesystem::create_directories(dir.file("d.xml"));
  EXPECT_EQ(readFails(dir.file("d.xml")), dir.file("d.xml") + ": is a directory, not a parameter file");
}

TEST(Parameters, FileAboveTheSizeLimitIsRefused) {
  TempDir dir;
  const std::string f = dir.file("big.xml");
  std::filesystem::resize_file(dir.write("big.xml", ""), kMaxParameterFileBytes + 1);  // sparse
  EXPECT_EQ(readFails(f), f + ": parameter file is " + std::to_string(kMaxParameterFileBytes + 1) +
                              " bytes, more than the limit of " + std::to_string(kMaxParameterFileBytes) + " bytes");
  std::filesystem::resize_file(f, 0);
  dir.write("big.xml", "<number_of_particles>4</number_of_particles>\n");
  EXPECT_EQ(parseParameterFile(f, demoTable()).getIntList("number_of_particles"), std::vector<int>{4});
}

TEST(Parameters, ListAboveTheLimitIsRefused) {
  std::string list;
  list.reserve(2 * (kMaxListValues + 1));
  for (std::size_t i = 0; i <= kMaxListValues; ++i) list += "1 ";
  ParseError e = parseFails("<number_of_particles>4</number_of_particles>\n<attribute_scales>" + list + "</attribute_scales>\n");
  EXPECT_EQ(e.issues().front().format(), "/cfg/bad.xml:2: tag <attribute_scales> lists " +
                                             std::to_string(kMaxListValues + 1) + " values, more than the limit of " +
                                             std::to_string(kMaxListValues));
}

TEST(Parameters, AttributeOnTheRootElementIsRefused) {
  ParseError e = parseFails("<optimize version=\"2\">\n<number_of_particles>4</number_of_particles>\n</optimize>\n");
  EXPECT_EQ(e.issues().front().format(),
            "/cfg/bad.xml:1: root element <optimize> has attribute 'version'; parameter files take no attributes");
}

TEST(Parameters, InputFilesListsInputTagsAndTheFile) {
  TempDir dir;
  dir.write("a.nrrd", "");
  const std::string p = dir.write("p.xml", "<number_of_particles>4</number_of_particles>\n<inputs>a.nrrd</inputs>\n");
  const auto files = parseParameterFile(p, demoTable()).inputFiles();
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].path, dir.file("a.nrrd"));
  EXPECT_EQ(files[0].role, "tag <inputs>");
  EXPECT_EQ(files[1].path, p);
  EXPECT_EQ(files[1].role, "parameter file");
}

}  // namespace pssm
