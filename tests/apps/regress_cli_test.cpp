// `vfsd regress` through the binary (issue 19): a suite recorded with --update passes unchanged (exit
// 0); the same suite with VFSD's integration tolerance 1000× looser (the real integrator, through the
// experiment entry's "tolerance") is worse on volume and on the position fingerprint, exits 1 and
// names the case; --update then a run exits 0; a corrupt or a missing golden record exits 2 naming it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.h"

namespace fs = std::filesystem;
using cli::vfsd;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// A suite of the shipped 90° cylinder bend (5 k vertices) with vfsd and membrane (which has no
/// integrator: the perturbation must leave it the same); `tolerance` replaces the scenario's 1e-7.
fs::path write_suite(const fs::path& dir, const std::string& name, const std::string& tolerance) {
  const std::string entry = "{\"file\": \"" + cli::scenario_dir() + "cylinder_bend90.json\", \"label\": \"cyl\"" +
                            (tolerance.empty() ? "" : ", \"tolerance\": " + tolerance) + "}";
  const fs::path p = dir / (name + ".json");
  std::ofstream(p) << R"({"name": "t", "experiment": {"scenarios": [)" << entry
                   << R"(], "methods": ["vfsd", "membrane"], "amounts": [1], "repetitions": 1},
      "golden": "golden", "properties": {"volume": {"tolerance": 1e-3}, "fingerprint": {"tolerance": 1e-6}}})";
  return p;
}

/// The report row of `property` in the output (the line that names it after the case id's row).
std::string row(const std::string& out, const std::string& property) {
  std::istringstream in(out);
  std::string line;
  bool in_case = false;
  while (std::getline(in, line)) {
    if (line.rfind("cyl-vfsd-a1.0000", 0) == 0) in_case = true;
    else if (!line.empty() && line[0] != ' ') in_case = false;
    if (in_case && line.find("  " + property + " ") != std::string::npos) return line;
  }
  return "";
}

class Regress : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = cli::temp_dir("vfsd_regress_cli");
    fs::remove_all(dir_ / "golden");
    good_ = write_suite(dir_, "good", "");
    loose_ = write_suite(dir_, "loose", "1e-4");  // the scenario's 1e-7, 1000× looser
    recorded_ = vfsd(cmd(good_, "run0") + " --update");
  }
  static std::string cmd(const fs::path& suite, const std::string& run) {
    return "regress " + suite.string() + " -q -o " + (dir_ / run).string();
  }
  static inline fs::path dir_, good_, loose_;
  static inline cli::CliRun recorded_;
};

// The first --update records one golden file per case and says so.
TEST_F(Regress, UpdateRecordsGoldenFiles) {
  ASSERT_EQ(recorded_.code, 0) << recorded_.out;
  EXPECT_THAT(recorded_.out, HasSubstr("new golden record"));
  EXPECT_TRUE(fs::exists(dir_ / "golden" / "cyl-vfsd-a1.0000.json"));
  EXPECT_TRUE(fs::exists(dir_ / "golden" / "cyl-membrane-a1.0000.json"));
  EXPECT_THAT(read(dir_ / "golden" / "cyl-vfsd-a1.0000.json"), HasSubstr("\"format\": \"vfsd-regression-golden/1\""));
}

// Run twice unchanged: exit 0, nothing regressed.
TEST_F(Regress, UnchangedRunPasses) {
  ASSERT_EQ(recorded_.code, 0);
  const cli::CliRun r = vfsd(cmd(good_, "run1") + " --junit " + (dir_ / "good.xml").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("2 cases: 0 regressed"));
  EXPECT_THAT(row(r.out, "volume"), HasSubstr("same"));
  EXPECT_THAT(row(r.out, "fingerprint"), HasSubstr("same"));
  const std::string xml = read(dir_ / "good.xml");
  EXPECT_THAT(xml, HasSubstr("<testcase classname=\"t.cyl\" name=\"cyl-vfsd-a1.0000\">"));
  EXPECT_THAT(xml, Not(HasSubstr("<failure")));
}

// A 1000× looser integration tolerance: the vfsd case is worse on volume and fingerprint, exit 1 and
// named; membrane (no integrator) stays the same. Then --update accepts it and a run passes.
TEST_F(Regress, LooserToleranceIsARegressionUntilUpdated) {
  ASSERT_EQ(recorded_.code, 0);
  const cli::CliRun r = vfsd(cmd(loose_, "run2") + " --junit " + (dir_ / "loose.xml").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(row(r.out, "volume"), HasSubstr("worse")) << r.out;
  EXPECT_THAT(row(r.out, "fingerprint"), HasSubstr("worse")) << r.out;
  EXPECT_THAT(r.out, HasSubstr("REGRESSED: cyl-vfsd-a1.0000\n"));
  EXPECT_THAT(r.out, HasSubstr("2 cases: 1 regressed"));
  const std::string xml = read(dir_ / "loose.xml");
  EXPECT_THAT(xml, HasSubstr("failures=\"1\""));
  EXPECT_THAT(xml, HasSubstr("<failure type=\"regression\" message=\"volume worse"));

  const cli::CliRun u = vfsd(cmd(loose_, "run3") + " --update");
  EXPECT_EQ(u.code, 0) << u.out;
  EXPECT_THAT(u.out, HasSubstr("cyl-vfsd-a1.0000.json:\n    volume "));
  EXPECT_THAT(u.out, HasSubstr("fingerprint moved"));
  const cli::CliRun again = vfsd(cmd(loose_, "run4"));
  EXPECT_EQ(again.code, 0) << again.out;
  // The good suite is now better on volume than the accepted golden record (and its fingerprint
  // differs): reported, and the golden record is kept.
  const std::string before = read(dir_ / "golden" / "cyl-vfsd-a1.0000.json");
  const cli::CliRun back = vfsd(cmd(good_, "run5"));
  EXPECT_THAT(back.out, HasSubstr("better results are kept out of the golden records"));
  EXPECT_EQ(read(dir_ / "golden" / "cyl-vfsd-a1.0000.json"), before);
  // Restore the golden records of the unperturbed suite for the other tests.
  ASSERT_EQ(vfsd(cmd(good_, "run6") + " --update").code, 0);
}

// A corrupt and a missing golden record: exit 2 with the path, before anything runs.
TEST_F(Regress, CorruptOrMissingGoldenIsBadInput) {
  ASSERT_EQ(recorded_.code, 0);
  const fs::path g = dir_ / "golden" / "cyl-membrane-a1.0000.json";
  const std::string saved = read(g);
  std::ofstream(g) << "{\"format\": \"vfsd-regression-golden/1\", \"case\": ";
  const cli::CliRun corrupt = vfsd(cmd(good_, "run7"));
  EXPECT_EQ(corrupt.code, 2) << corrupt.out;
  EXPECT_THAT(corrupt.out, HasSubstr(g.string() + ": corrupt golden record"));
  fs::remove(g);
  const cli::CliRun missing = vfsd(cmd(good_, "run8"));
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_THAT(missing.out, HasSubstr(g.string() + ": golden record missing"));
  std::ofstream(g) << saved;
  EXPECT_EQ(vfsd(cmd(good_, "run9")).code, 0);
}

// Golden records that parse but cannot be right: another case's record under this case's name, a
// negative |ΔV/V|. Exit 2 naming the file and key (they were used and gave "worse", exit 1).
TEST_F(Regress, ImpossibleGoldenIsBadInput) {
  ASSERT_EQ(recorded_.code, 0);
  const fs::path g = dir_ / "golden" / "cyl-vfsd-a1.0000.json";
  const std::string saved = read(g);
  std::string edited = saved;
  const auto at = edited.find("\"volume\": ");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, edited.find_first_of(",\n", at) - at, "\"volume\": -5");
  std::ofstream(g) << edited;
  const cli::CliRun negative = vfsd(cmd(good_, "run11"));
  EXPECT_EQ(negative.code, 2) << negative.out;
  EXPECT_THAT(negative.out, HasSubstr(g.string() + ": corrupt golden record: key 'values.volume': -5 is negative"));
  std::ofstream(g) << read(dir_ / "golden" / "cyl-membrane-a1.0000.json");
  const cli::CliRun other = vfsd(cmd(good_, "run12"));
  EXPECT_EQ(other.code, 2) << other.out;
  EXPECT_THAT(other.out, HasSubstr(g.string() + ": corrupt golden record: key 'case' is \"cyl-membrane-a1.0000\""));
  std::ofstream(g) << saved;
  EXPECT_EQ(vfsd(cmd(good_, "run13")).code, 0);
}

// Bad suites: an unknown property names its key; --fail-on-speed must be a ratio above 1.
TEST_F(Regress, BadSuiteIsBadInput) {
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << R"({"name": "b", "experiment": {"scenarios": [")" << cli::scenario_dir()
                     << R"(cylinder_bend90.json"], "methods": ["vfsd"], "amounts": [1]}, "properties": {"volum": true}})";
  const cli::CliRun r = vfsd("regress " + bad.string() + " -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("key 'properties.volum': unknown property"));
  const cli::CliRun s = vfsd(cmd(good_, "run10") + " --fail-on-speed 0.5");
  EXPECT_EQ(s.code, 2);
  EXPECT_THAT(s.out, HasSubstr("--fail-on-speed 0.5"));
}

}  // namespace

namespace {

// `vfsd experiment` exits 1 when a cell failed and says how many (issue 19); --allow-failures keeps
// the old exit 0. The failing entry passes the up-front checks (its mesh file exists) but its mesh
// cannot be read: its cells fail, the others run.
TEST(ExperimentExit, FailedCellsExitOneUnlessAllowed) {
  const fs::path dir = cli::temp_dir("vfsd_experiment_exit");
  std::ofstream(dir / "broken.off") << "not a mesh\n";
  std::ofstream(dir / "e.json") << R"({"name": "e", "scenarios": [")" << cli::scenario_dir()
                                << R"(box_bend90.json", {"file": ")" << cli::scenario_dir()
                                << R"(box_bend90.json", "label": "broken", "mesh": "broken.off"}],
      "methods": ["rigid-handle"], "amounts": [1], "repetitions": 1, "metrics": ["volume"]})";
  fs::remove_all(dir / "o1");
  const cli::CliRun r = vfsd("experiment " + (dir / "e.json").string() + " -o " + (dir / "o1").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("1 of 2 cells FAILED"));
  fs::remove_all(dir / "o2");
  const cli::CliRun a =
      vfsd("experiment " + (dir / "e.json").string() + " -o " + (dir / "o2").string() + " --allow-failures");
  EXPECT_EQ(a.code, 0) << a.out;
  EXPECT_THAT(a.out, HasSubstr("2 cells run (1 failed)"));
}

// A bad scenario (a negative threshold) or a bad mesh override is bad input before any cell runs
// (exit 2 naming the file and key), as `vfsd regress` treats its inputs; it used to be a failed cell
// recorded when the sweep reached it. A missing optional scenario is still skipped.
TEST(ExperimentExit, BadScenarioIsBadInputBeforeAnyCell) {
  const fs::path dir = cli::temp_dir("vfsd_experiment_bad_scenario");
  std::string box = read(cli::scenario_dir() + "box_bend90.json");
  const auto at = box.find("\"threshold\": 0.05");
  ASSERT_NE(at, std::string::npos);
  box.replace(at, std::string("\"threshold\": 0.05").size(), "\"threshold\": -0.1");
  std::ofstream(dir / "negative.json") << box;
  const std::string good = "\"" + cli::scenario_dir() + "box_bend90.json\"";
  const auto experiment = [&](const std::string& name, const std::string& second) {
    std::ofstream(dir / name) << R"({"name": "e", "scenarios": [)" << good << ", " << second
                              << R"(, {"file": "absent.json", "optional": true}],
        "methods": ["rigid-handle"], "amounts": [1], "repetitions": 1, "metrics": ["volume"]})";
    fs::remove_all(dir / "o");
    return vfsd("experiment " + (dir / name).string() + " -q -o " + (dir / "o").string());
  };
  const cli::CliRun r = experiment("threshold.json", "\"negative.json\"");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr((dir / "negative.json").string() + ": key 'boundaries.inner.threshold'"));
  EXPECT_FALSE(fs::exists(dir / "o" / "cells" / "0000-box_bend90-rigid-handle-a1.0000.json")) << "a cell ran";
  const cli::CliRun m = experiment("mesh.json", "{\"file\": " + good + ", \"label\": \"nope\", \"mesh\": \"builtin:nope\"}");
  EXPECT_EQ(m.code, 2) << m.out;
  EXPECT_THAT(m.out, HasSubstr((dir / "mesh.json").string() + ": scenario 'nope': key 'mesh': builtin:nope: unknown builtin mesh"));
  EXPECT_FALSE(fs::exists(dir / "o" / "cells" / "0000-box_bend90-rigid-handle-a1.0000.json")) << "a cell ran";
  const cli::CliRun ok = experiment("ok.json", "{\"file\": " + good + ", \"label\": \"again\"}");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

}  // namespace
