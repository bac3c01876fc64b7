// Regression suites and golden records (issue 19): the suite parser's properties and case rules, the
// fingerprint sample, the golden record's round trip and its corrupt forms, and the verdicts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "methods/method_registry.h"
#include "sweep/regression.h"
#include "sweep/regression_suite.h"

namespace vfsd::sweep {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kSuite = "/tmp/suite_dir/s.json";

std::string suite_text(const std::string& extra) {
  return R"({"name": "s", "experiment": {"scenarios": [{"file": "a.json", "label": "a"}, {"file": "b.json", "label": "b"}],
             "methods": ["vfsd", "membrane"], "amounts": [0.5, 1]})" +
         extra + "}";
}

std::size_t index_of(const std::string& property) {
  const auto& n = regression_property_names();
  return static_cast<std::size_t>(std::find(n.begin(), n.end(), property) - n.begin());
}

CaseState state(double volume, int intersections) {
  CaseState s;
  s.id = "a-vfsd-a1.0000";
  s.scenario = "a";
  s.method = "vfsd";
  s.amount = 1;
  s.values.assign(regression_property_names().size(), std::nullopt);
  s.values[index_of("volume")] = volume;
  s.values[index_of("self_intersections")] = intersections;
  s.values[index_of("flipped_faces")] = 0;
  s.values[index_of("handle_rigidity")] = 1e-16;
  s.values[index_of("fixed_drift")] = 0;
  s.values[index_of("speed")] = 2.0;
  Fingerprint f;
  f.vertices = 10;
  f.diagonal = 2.0;
  f.indices = {1, 5};
  f.positions = {{0.1, 0.2, 0.3}, {1.0, -2.5, 3.25}};
  s.fingerprint = f;
  return s;
}

const PropertyCheck& check(const CaseReport& r, const std::string& property) {
  for (const auto& c : r.checks)
    if (c.property == property) return c;
  ADD_FAILURE() << "no check of " << property;
  static PropertyCheck none;
  return none;
}

TEST(RegressionSuite, DefaultsPropertiesAndRulesMerge) {
  const RegressionSuite s = parse_suite(
      suite_text(R"(, "properties": {"volume": {"max": 2, "tolerance": 0.01}, "speed": false},
                    "cases": [{"method": "membrane", "properties": {"volume": {"max": null}}},
                              {"scenario": "b", "amount": 1, "properties": {"fingerprint": {"tolerance": 1e-3}}}])"),
      kSuite);
  EXPECT_EQ(s.golden_dir, fs::path("/tmp/suite_dir/s.golden"));
  EXPECT_EQ(s.experiment.name, "s");
  // The properties' metrics are added to the experiment's.
  EXPECT_NE(std::find(s.experiment.metrics.begin(), s.experiment.metrics.end(), "regions"), s.experiment.metrics.end());
  const CaseProperties a = s.properties_of("a", "vfsd", 1.0);
  EXPECT_EQ(a.at("volume").max, 2.0);
  EXPECT_DOUBLE_EQ(a.at("volume").tolerance, 0.01);
  EXPECT_FALSE(a.at("speed").enabled);
  EXPECT_EQ(a.at("fixed_drift").max, 0.0);  // default
  EXPECT_DOUBLE_EQ(a.at("fingerprint").tolerance, 1e-6);
  const CaseProperties m = s.properties_of("a", "membrane", 1.0);
  EXPECT_FALSE(m.at("volume").max.has_value());
  EXPECT_DOUBLE_EQ(m.at("volume").tolerance, 0.01);  // a rule replaces only the keys it names
  EXPECT_DOUBLE_EQ(s.properties_of("b", "vfsd", 1.0).at("fingerprint").tolerance, 1e-3);
  EXPECT_DOUBLE_EQ(s.properties_of("b", "vfsd", 0.5).at("fingerprint").tolerance, 1e-6);
}

TEST(RegressionSuite, BadFieldsNameTheirKey) {
  const auto fails = [](const std::string& extra, const std::string& msg) {
    try {
      parse_suite(suite_text(extra), kSuite);
      ADD_FAILURE() << extra << " parsed";
    } catch (const InvalidInput& e) {
      EXPECT_THAT(e.what(), HasSubstr(msg)) << extra;
    }
  };
  fails(R"(, "properties": {"volum": true})", "key 'properties.volum': unknown property");
  fails(R"(, "properties": {"volume": {"max": -1}})", "key 'properties.volume.max': must be ≥ 0");
  fails(R"(, "properties": {"volume": 3})", "key 'properties.volume': expected true, false or an object");
  fails(R"(, "cases": [{"scenario": "zz", "properties": {}}])", "key 'cases[0].scenario': no scenario");
  fails(R"(, "cases": [{"method": "arap", "properties": {}}])", "key 'cases[0].method'");
  fails(R"(, "speed_reference": {"method": "arap"})", "key 'speed_reference': matches no cell");
  fails(R"(, "fingerprint_samples": 0)", "key 'fingerprint_samples'");
  fails(R"(, "goldne": "x")", "key 'goldne': unknown key");
  EXPECT_THROW(parse_suite(R"({"name": "s"})", kSuite), InvalidInput);
}

// The committed suites parse, and every case of the quick suite (which CI runs) has a readable golden
// record, except optional entries (the GLSL backend without a GL context when it was recorded).
TEST(RegressionSuite, CommittedSuitesParseAndQuickHasItsGoldenRecords) {
  const fs::path dir = fs::path(VFSD_SOURCE_DIR) / "experiments" / "regression";
  EXPECT_NO_THROW(load_suite(dir / "full.json"));
  const RegressionSuite quick = load_suite(dir / "quick.json");
  int read = 0;
  for (const Cell& c : enumerate_cells(quick.experiment)) {
    const fs::path g = quick.golden_dir / (case_id(c) + ".json");
    if (quick.experiment.methods[static_cast<std::size_t>(c.method)].optional && !fs::exists(g)) continue;
    const CaseState s = read_golden(g);
    EXPECT_EQ(s.id, case_id(c));
    ++read;
  }
  EXPECT_GE(read, 70);
  // Every registered method is in the quick suite (a new method joins it with its golden records).
  for (const MethodInfo& m : method_registry())
    EXPECT_TRUE(std::any_of(quick.experiment.methods.begin(), quick.experiment.methods.end(),
                            [&](const MethodEntry& e) { return e.name == m.name; }))
        << m.name << " is not in experiments/regression/quick.json";
}

TEST(RegressionSuite, CaseIdDropsTheCellIndex) {
  Cell c;
  c.id = "0007-box-vfsd-glsl-a1.0000";
  EXPECT_EQ(case_id(c), "box-vfsd-glsl-a1.0000");
}

TEST(Fingerprint, SampleSpreadsOverAllVerticesAndTheMovingOnes) {
  std::vector<int> moving;
  for (int i = 900; i < 1000; ++i) moving.push_back(i);
  const std::vector<int> idx = fingerprint_indices(1000, moving, 40);
  EXPECT_EQ(idx.size(), 40u);
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  EXPECT_EQ(std::count_if(idx.begin(), idx.end(), [](int i) { return i >= 900; }), 22);  // 20 + 2 of the spread
  EXPECT_EQ(idx.front(), 25);  // ⌊(½)·1000/20⌋
  EXPECT_EQ(fingerprint_indices(5, {}, 256), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(fingerprint_indices(0, {}, 10).empty());
}

TEST(GoldenRecord, RoundTripsAndIsDiffFriendly) {
  const CaseState s = state(0.0123, 4);
  const std::string text = golden_text(s);
  EXPECT_THAT(text, HasSubstr("\"indices\": [1,5]"));  // number arrays on one line
  EXPECT_THAT(text, HasSubstr("[0.1,0.2,0.3]"));
  // Named as vfsd regress names it: the case id (read_golden checks the record's "case" against it).
  const fs::path p = fs::temp_directory_path() / ("golden_rt_" + std::to_string(::getpid())) / (s.id + ".json");
  write_golden(p, s);
  const CaseState back = read_golden(p);
  EXPECT_EQ(back.id, s.id);
  EXPECT_EQ(back.values, s.values);
  ASSERT_TRUE(back.fingerprint);
  EXPECT_EQ(back.fingerprint->indices, s.fingerprint->indices);
  EXPECT_EQ(back.fingerprint->positions, s.fingerprint->positions);
  EXPECT_TRUE(golden_changes(back, s).empty());
  fs::remove_all(p.parent_path());
}

TEST(GoldenRecord, CorruptOrMissingNamesThePath) {
  const fs::path dir = fs::temp_directory_path() / ("golden_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto fails = [&](const std::string& text, const std::string& msg) {
    const fs::path p = dir / "a-vfsd-a1.0000.json";
    std::ofstream(p) << text;
    try {
      read_golden(p);
      ADD_FAILURE() << text << " read";
    } catch (const InvalidInput& e) {
      EXPECT_THAT(e.what(), HasSubstr(p.string() + ": corrupt golden record: " + msg)) << text;
    }
  };
  fails("{", "not valid JSON");
  fails(R"({"format": "other"})", "key 'format'");
  std::string good = golden_text(state(1, 0));
  fails(good.replace(good.find("\"status\": \"ok\""), 14, "\"status\": \"meh\""), "key 'status'");
  good = golden_text(state(1, 0));
  fails(good.replace(good.find("\"indices\": [1,5]"), 16, "\"indices\": [1,50]"), "key 'fingerprint.indices': 50 out of range");
  // Records that parse but cannot be right: another case's (copied or renamed), a negative magnitude.
  good = golden_text(state(1, 0));
  fails(good.replace(good.find("\"case\": \"a-vfsd-a1.0000\""), 24, "\"case\": \"b-vfsd-a1.0000\""),
        "key 'case' is \"b-vfsd-a1.0000\", but this is the record of case \"a-vfsd-a1.0000\"");
  fails(golden_text(state(-5, 0)), "key 'values.volume': -5 is negative, but it stores a magnitude");
  fails(golden_text(state(1, -1)), "key 'values.self_intersections': -1 is negative");
  try {
    read_golden(dir / "none.json");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "none.json").string() + ": golden record missing"));
  }
  fs::remove_all(dir);
}

TEST(Verdicts, BetterSameWorseBroken) {
  const RegressionSuite suite =
      parse_suite(suite_text(R"(, "properties": {"volume": {"max": 1, "tolerance": 0.01}})"), kSuite);
  const CaseProperties p = suite.properties_of("a", "vfsd", 1.0);
  const CaseState golden = state(0.5, 4);
  EXPECT_FALSE(check_case(golden, golden, p, std::nullopt).regressed());
  EXPECT_EQ(check(check_case(golden, golden, p, std::nullopt), "fingerprint").verdict, Verdict::Same);

  CaseState n = state(0.505, 4);  // within tolerance
  EXPECT_EQ(check(check_case(n, golden, p, std::nullopt), "volume").verdict, Verdict::Same);
  n = state(0.52, 4);
  auto r = check_case(n, golden, p, std::nullopt);
  EXPECT_EQ(check(r, "volume").verdict, Verdict::Worse);
  EXPECT_TRUE(r.regressed());
  n = state(0.4, 3);
  r = check_case(n, golden, p, std::nullopt);
  EXPECT_EQ(check(r, "volume").verdict, Verdict::Better);
  EXPECT_EQ(check(r, "self_intersections").verdict, Verdict::Better);
  EXPECT_FALSE(r.regressed());
  EXPECT_TRUE(r.improved());
  n = state(0.5, 5);  // one more intersecting pair than golden
  EXPECT_EQ(check(check_case(n, golden, p, std::nullopt), "self_intersections").verdict, Verdict::Worse);
  // Above the absolute bound is worse even when golden was too.
  const CaseState high = state(1.5, 4);
  EXPECT_EQ(check(check_case(high, high, p, std::nullopt), "volume").verdict, Verdict::Worse);
  // Fingerprint: 1e-5 of the diagonal 2 moved is above 1e-6.
  n = state(0.5, 4);
  n.fingerprint->positions[1][2] += 2e-5;
  r = check_case(n, golden, p, std::nullopt);
  EXPECT_EQ(check(r, "fingerprint").verdict, Verdict::Worse);
  EXPECT_EQ(check(r, "fingerprint").now, "1e-05");
  EXPECT_THAT(golden_changes(golden, n), ::testing::Contains(HasSubstr("fingerprint moved 1e-05")));
  n.fingerprint->vertices = 11;
  EXPECT_EQ(check(check_case(n, golden, p, std::nullopt), "fingerprint").verdict, Verdict::Broken);
  // A failed cell is broken; a value no longer measured is broken.
  n = state(0.5, 4);
  n.status = "failed";
  n.error = "boom";
  n.fingerprint.reset();
  r = check_case(n, golden, p, std::nullopt);
  EXPECT_EQ(check(r, "status").verdict, Verdict::Broken);
  EXPECT_EQ(check(r, "fingerprint").verdict, Verdict::Broken);
  n = state(0.5, 4);
  n.values[index_of("volume")].reset();
  EXPECT_EQ(check(check_case(n, golden, p, std::nullopt), "volume").verdict, Verdict::Broken);
  // Band violations apply to neither (both null): no row.
  r = check_case(golden, golden, p, std::nullopt);
  EXPECT_TRUE(std::none_of(r.checks.begin(), r.checks.end(), [](const PropertyCheck& c) { return c.property == "band_violations"; }));
}

TEST(Verdicts, SpeedFailsOnlyWithFailOnSpeed) {
  const RegressionSuite suite = parse_suite(suite_text(""), kSuite);
  const CaseProperties p = suite.properties_of("a", "vfsd", 1.0);
  const CaseState golden = state(0.5, 4);  // speed ratio 2
  CaseState slow = golden;
  slow.values[index_of("speed")] = 7.0;  // 3.5× slower relative to the reference
  auto r = check_case(slow, golden, p, std::nullopt);
  EXPECT_EQ(check(r, "speed").verdict, Verdict::Worse);
  EXPECT_FALSE(check(r, "speed").counts);
  EXPECT_FALSE(r.regressed());
  EXPECT_TRUE(check_case(slow, golden, p, 3.0).regressed());
  EXPECT_FALSE(check_case(slow, golden, p, 4.0).regressed());
}

TEST(Report, TableAndJUnitNameTheRegressedCase) {
  const RegressionSuite suite = parse_suite(suite_text(""), kSuite);
  const CaseProperties p = suite.properties_of("a", "vfsd", 1.0);
  std::vector<CaseReport> reports = {check_case(state(0.9, 4), state(0.5, 4), p, std::nullopt)};
  CaseReport skipped;
  skipped.id = "b-vfsd-glsl-a1.0000";
  skipped.scenario = "b";
  skipped.skipped = true;
  skipped.skip_reason = "no GL";
  reports.push_back(skipped);
  const std::string table = format_report(reports);
  EXPECT_THAT(table, HasSubstr("2 cases: 1 regressed, 0 better, 0 same, 1 skipped"));
  EXPECT_THAT(table, HasSubstr("REGRESSED: a-vfsd-a1.0000\n"));
  const std::string xml = junit_xml("s<&>", reports, 1.5);
  EXPECT_THAT(xml, HasSubstr("<testsuite name=\"s&lt;&amp;&gt;\" tests=\"2\" failures=\"1\" errors=\"0\" skipped=\"1\""));
  EXPECT_THAT(xml, HasSubstr("<failure type=\"regression\" message=\"volume worse (golden 0.5, now 0.9)\">"));
  EXPECT_THAT(xml, HasSubstr("<skipped message=\"no GL\"/>"));
}

}  // namespace
}  // namespace vfsd::sweep
