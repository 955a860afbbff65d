// optimize_summary.json / initialize_summary.json (detail::writeSummary, Libs/Optimize/src/RunOutputs.h):
// written through nlohmann::json and read back with it: keys in order, values exact, strings that
// need escaping intact, non-finite numbers as null, the same bytes for the same inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "RunOutputs.h"
#include "TempDir.h"
#include "pssm/IO/ParameterTable.h"
#include "pssm/IO/Parameters.h"

using namespace pssm;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) { return test::readAll(p.string()); }

const ParameterTable& summaryTable() {
  static const ParameterTable t = [] {
    ParameterTable table("summary-test", "Parameters of the summary test.");
    table.add("number_of_particles", ParamType::Int, "128", "Particles.");
    table.add("input_name", ParamType::String, "", "A file name with characters JSON must escape.");
    table.add("ending_regularization", ParamType::Double, "0.1", "Alpha at the end.");
    return table;
  }();
  return t;
}

// Quote, backslash, tab, a control character, a newline and non-ASCII UTF-8 (é, 形).
const std::string kAwkward = "sub\"ject\\01\t\x01\n_\xC3\xA9_\xE5\xBD\xA2.nrrd";

RunSummary sampleSummary() {
  RunSummary s;
  s.dimension = 2;
  s.shapes = 5;
  s.domainsPerShape = 2;
  s.particles = {64, 32};
  s.totalIterations = 1234567890123L;
  s.phases = {{"split 1", 10, 0.25, 1.5, 1.25}, {"optimize \"final\"", 300, 12.125, 0.1 + 0.2, 1.0 / 3.0}};
  s.finalSamplingEnergy = -1.2345678901234567e-5;
  s.finalCorrespondenceEnergy = 3.0e300;
  s.finalAlpha = 0.1;
  s.finalCoverage = 2.0 / 3.0;
  s.notConverged = {{"procrustes", "init3", 7}, {"initial_alignment", kAwkward, 100}};
  return s;
}

}  // namespace

TEST(RunSummaryJson, WritesEveryKeyInOrderAndReadsBackExactly) {
  const test::TempDir tmp;
  const fs::path dir = tmp.path();
  Parameters p(summaryTable());
  p.set("input_name", kAwkward);
  p.set("number_of_particles", "64");
  const RunSummary s = sampleSummary();
  detail::writeSummary((dir / "optimize_summary.json").string(), p, s, 3);

  const auto j = nlohmann::ordered_json::parse(slurp(dir / "optimize_summary.json"));
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"parameters", "dimension", "shapes", "domains_per_shape",
                                            "particles_per_domain", "threads", "total_iterations", "phases",
                                            "final_sampling_energy", "final_correspondence_energy", "final_alpha",
                                            "final_coverage", "final_mean_sigma", "not_converged"}));
  // parameters: every key of the table, as text, in table order
  const auto& params = j.at("parameters");
  ASSERT_EQ(params.size(), 3u);
  EXPECT_EQ(params.begin().key(), "number_of_particles");
  EXPECT_EQ(params.at("number_of_particles"), "64");
  EXPECT_EQ(params.at("input_name").get<std::string>(), kAwkward);
  EXPECT_EQ(params.at("ending_regularization"), "0.1");

  EXPECT_FALSE(j.contains("geodesics"));  // only for runs that report them
  {
    RunSummary g = s;
    RunSummary::GeodesicDomainSummary d;
    d.vertices = 2000;
    d.tableRadius = 0.1 + 0.2;
    d.pairs = 123456789012LL;
    d.lookupBytes = 3 * 1048576;
    d.interactions = 4000;
    d.acrossGap = 12;
    d.acrossGapUsed = 0;
    g.geodesics = {d};
    g.finalUpdates = 4;
    g.finalIntrinsicUpdates = 3;
    detail::writeSummary((dir / "geodesic_summary.json").string(), p, g, 1);
    const auto k = nlohmann::ordered_json::parse(slurp(dir / "geodesic_summary.json"));
    ASSERT_EQ(k.at("geodesics").size(), 1u);
    const auto& e = k.at("geodesics")[0];
    EXPECT_EQ(e.at("vertices"), 2000);
    EXPECT_EQ(e.at("table_radius").get<double>(), 0.1 + 0.2);
    EXPECT_EQ(e.at("stored_pairs").get<long long>(), 123456789012LL);
    EXPECT_EQ(e.at("lookup_mib").get<double>(), 3.0);
    EXPECT_EQ(e.at("final_interactions"), 4000);
    EXPECT_EQ(e.at("final_pairs_across_gaps"), 12);
    EXPECT_EQ(e.at("final_interactions_across_gaps"), 0);
    EXPECT_EQ(k.at("final_geodesic_update_fraction").get<double>(), 0.75);
  }
  EXPECT_EQ(j.at("dimension"), 2);
  EXPECT_EQ(j.at("shapes"), 5);
  EXPECT_EQ(j.at("domains_per_shape"), 2);
  EXPECT_EQ(j.at("particles_per_domain").get<std::vector<int>>(), (std::vector<int>{64, 32}));
  EXPECT_EQ(j.at("threads"), 3);
  EXPECT_EQ(j.at("total_iterations").get<long>(), 1234567890123L);
  ASSERT_EQ(j.at("phases").size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& ph = j["phases"][i];
    EXPECT_EQ(ph.at("name").get<std::string>(), s.phases[i].name);
    EXPECT_EQ(ph.at("iterations"), s.phases[i].iterations);
    EXPECT_EQ(ph.at("seconds").get<double>(), s.phases[i].seconds);
    EXPECT_EQ(ph.at("coverage").get<double>(), s.phases[i].coverage);  // 0.30000000000000004, bit for bit
    EXPECT_EQ(ph.at("coverage_mean").get<double>(), s.phases[i].coverageMean);
  }
  EXPECT_EQ(j.at("final_sampling_energy").get<double>(), s.finalSamplingEnergy);
  EXPECT_EQ(j.at("final_correspondence_energy").get<double>(), s.finalCorrespondenceEnergy);
  EXPECT_EQ(j.at("final_alpha").get<double>(), 0.1);
  EXPECT_EQ(j.at("final_coverage").get<double>(), 2.0 / 3.0);
  ASSERT_EQ(j.at("not_converged").size(), 2u);
  EXPECT_EQ(j["not_converged"][0].at("what"), "procrustes");
  EXPECT_EQ(j["not_converged"][0].at("where"), "init3");
  EXPECT_EQ(j["not_converged"][0].at("count"), 7);
  EXPECT_EQ(j["not_converged"][1].at("where").get<std::string>(), kAwkward);

  // Escapes as JSON spells them; UTF-8 kept as is.
  const std::string text = slurp(dir / "optimize_summary.json");
  EXPECT_NE(text.find(R"("sub\"ject\\01\t\u0001\n_)" "\xC3\xA9_\xE5\xBD\xA2.nrrd\""), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(RunSummaryJson, SameInputsGiveTheSameBytes) {
  const test::TempDir tmp;
  const fs::path dir = tmp.path();
  Parameters p(summaryTable());
  p.set("input_name", kAwkward);
  detail::writeSummary((dir / "a.json").string(), p, sampleSummary(), 1);
  detail::writeSummary((dir / "b.json").string(), p, sampleSummary(), 1);
  EXPECT_EQ(slurp(dir / "a.json"), slurp(dir / "b.json"));
  RunSummary other = sampleSummary();
  other.finalAlpha = std::nextafter(0.1, 1.0);  // one ulp apart: a different file
  detail::writeSummary((dir / "c.json").string(), p, other, 1);
  EXPECT_NE(slurp(dir / "a.json"), slurp(dir / "c.json"));
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "c.json")).at("final_alpha").get<double>(), other.finalAlpha);
}

TEST(RunSummaryJson, NonFiniteNumbersAreNullAndInvalidUtf8IsReplaced) {
  const test::TempDir tmp;
  const fs::path dir = tmp.path();
  Parameters p(summaryTable());
  p.set("input_name", "bad\xFFname.nrrd");  // not UTF-8 (a Latin-1 file name, say)
  RunSummary s = sampleSummary();
  s.finalSamplingEnergy = std::numeric_limits<double>::quiet_NaN();
  s.finalCorrespondenceEnergy = std::numeric_limits<double>::infinity();
  s.phases[0].coverage = -std::numeric_limits<double>::infinity();
  detail::writeSummary((dir / "s.json").string(), p, s, 1);
  const auto j = nlohmann::json::parse(slurp(dir / "s.json"));  // valid JSON
  EXPECT_TRUE(j.at("final_sampling_energy").is_null());
  EXPECT_TRUE(j.at("final_correspondence_energy").is_null());
  EXPECT_TRUE(j.at("phases")[0].at("coverage").is_null());
  EXPECT_EQ(j.at("final_alpha").get<double>(), 0.1);
  EXPECT_EQ(j.at("parameters").at("input_name").get<std::string>(), "bad\xEF\xBF\xBDname.nrrd");  // U+FFFD
}
