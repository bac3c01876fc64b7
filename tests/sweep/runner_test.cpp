// The runner in process: records and rows per cell, failures recorded and the sweep continued,
// interruption discarding nothing finished, resume skipping finished cells with identical results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "deform/vfsd_deformer.h"
#include "sweep/reports.h"
#include "sweep/runner.h"
#include "sweep/test_helpers.h"
#include "support/scenarios.h"

namespace vfsd::sweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

/// Leaves the mesh at rest (a deterministic, cheap method).
class RestDeformer final : public Deformer {
 public:
  std::string method() const override { return "rest"; }
  void prepare(std::shared_ptr<const Problem> p) override { problem_ = std::move(p); }
  DeformResult deform(double) override {
    DeformResult r;
    r.positions = problem_->rest.V;
    r.normals = Positions::Zero(r.positions.rows(), 3);
    r.deform_ms = 0.01;
    return r;
  }

 private:
  std::shared_ptr<const Problem> problem_;
};

/// Fails every deform (a solver failure must be recorded, not abort the sweep).
class BrokenDeformer final : public Deformer {
 public:
  std::string method() const override { return "broken"; }
  void prepare(std::shared_ptr<const Problem>) override {}
  DeformResult deform(double) override { VFSD_THROW(SolverFailure, "broken: factorisation failed (test)"); }
};

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vfsd_exp_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A 2-scenario experiment on tiny cylinders (16 segments, 20 rings).
ExperimentSpec tiny_spec(const fs::path& dir, const std::string& methods = R"(["vfsd","rest","broken",{"name":"nope","optional":true}])") {
  test::CylinderCase c;
  c.segments = 16;
  c.rings = 20;
  std::ofstream(dir / "cyl.json") << test::cylinder_json(c);
  c.motion = R"({"type":"rotate","axis":[0,1,0],"angle_deg":60})";
  std::ofstream(dir / "cyl_y.json") << test::cylinder_json(c);
  const std::string text = R"({"name":"tiny","scenarios":["cyl.json","cyl_y.json",{"file":"missing.json","optional":true}],
    "methods":)" + methods + R"(,"amounts":[0.5,1],"repetitions":2,"metrics":["volume"]})";
  std::ofstream(dir / "e.json") << text;
  return load_experiment(dir / "e.json");
}

json report_fn(const Problem& p, const Deformer& d, double amount, const DeformResult& r, const std::vector<std::string>&) {
  json j;
  j["scenario"] = p.name;
  j["method"] = d.method();
  j["backend"] = d.backend();
  j["amount"] = amount;
  j["vertices"] = p.rest.num_vertices();
  j["faces"] = p.rest.num_faces();
  j["regions"] = {{"support", p.regions.count(Region::Support)}};
  j["metrics"] = {{"position_sum", r.positions.sum()}};
  j["integration"] = nullptr;
  return j;
}

RunnerSettings settings_for(const fs::path& out) {
  RunnerSettings s;
  s.output_dir = out;
  s.make_method = [](const std::string& m) -> std::unique_ptr<Deformer> {
    if (m == "vfsd") return std::make_unique<VfsdDeformer>(VfsdSettings{.threads = 1});
    if (m == "rest") return std::make_unique<RestDeformer>();
    if (m == "broken") return std::make_unique<BrokenDeformer>();
    VFSD_THROW(InvalidInput, "unknown method '", m, "'");
  };
  s.make_report = report_fn;
  s.build_type = "test";
  return s;
}

/// A record without its timings (what must be reproducible).
json without_timings(json r) {
  r.erase("timing");
  return r;
}

TEST(Runner, RecordsEveryCellAndContinuesAfterFailures) {
  const fs::path dir = fresh_dir("full");
  const ExperimentSpec spec = tiny_spec(dir);
  const RunResult r = run_experiment(spec, settings_for(dir / "out"));
  // 2 scenarios × 3 available methods × 2 amounts; "nope" and missing.json are unavailable.
  EXPECT_EQ(r.ran, 12);
  EXPECT_EQ(r.failed, 4);
  EXPECT_EQ(r.unavailable, 2 * 2 + 4 * 2);
  EXPECT_FALSE(r.interrupted);
  const auto lines = read_lines(dir / "out" / "cells.csv");
  ASSERT_EQ(lines.size(), 13u);
  EXPECT_THAT(lines[0], HasSubstr("index,id,scenario,method"));
  const auto cells = enumerate_cells(spec);
  int ok = 0, failed = 0;
  for (const auto& c : cells) {
    const json rec = read_complete_record(dir / "out", c);
    const std::string m = spec.methods[c.method].name;
    if (m == "nope" || spec.scenarios[c.scenario].label == "missing") {
      EXPECT_TRUE(rec.is_null()) << c.id;
      continue;
    }
    ASSERT_FALSE(rec.is_null()) << c.id;
    if (m == "broken") {
      EXPECT_EQ(rec["status"], "failed");
      EXPECT_THAT(rec["error"].get<std::string>(), HasSubstr("factorisation failed"));
      ++failed;
    } else {
      EXPECT_EQ(rec["status"], "ok") << rec.dump();
      EXPECT_EQ(rec["timing"]["deform_ms"]["all"].size(), 2u);
      ++ok;
    }
  }
  EXPECT_EQ(ok, 8);
  EXPECT_EQ(failed, 4);
  // No temporary file is left behind.
  for (const auto& e : fs::recursive_directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  // Reports.
  const auto written = write_reports(spec, dir / "out", static_cast<int>(cells.size()));
  ASSERT_EQ(written.size(), 1u);
  std::ifstream md(dir / "out" / "summary.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_THAT(ss.str(), HasSubstr("| cyl | vfsd | 2 / 0 |"));
  EXPECT_THAT(ss.str(), HasSubstr("| cyl | broken | 0 / 2 |"));
}

TEST(Runner, RefusesAnExistingFolderWithoutResume) {
  const fs::path dir = fresh_dir("refuse");
  const ExperimentSpec spec = tiny_spec(dir, R"(["rest"])");
  run_experiment(spec, settings_for(dir / "out"));
  EXPECT_THROW(run_experiment(spec, settings_for(dir / "out")), InvalidInput);
}

TEST(Runner, InterruptedThenResumedEqualsUninterrupted) {
  const fs::path dir = fresh_dir("resume");
  const ExperimentSpec spec = tiny_spec(dir, R"(["vfsd","rest"])");
  run_experiment(spec, settings_for(dir / "whole"));

  // Interrupt once 3 cells are written (the flag is polled between cells and repetitions).
  RunnerSettings s = settings_for(dir / "split");
  s.cancelled = [&] {
    const auto n = std::distance(fs::directory_iterator(dir / "split" / "cells"), fs::directory_iterator{});
    return n >= 3;
  };
  const RunResult first = run_experiment(spec, s);
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.ran, 3);
  EXPECT_EQ(read_lines(dir / "split" / "cells.csv").size(), 4u);

  RunnerSettings s2 = settings_for(dir / "split");
  s2.resume = true;
  const RunResult second = run_experiment(spec, s2);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.resumed, 3);
  EXPECT_EQ(second.ran, 8 - 3);
  EXPECT_EQ(rows_without_timings(dir / "split" / "cells.csv"), rows_without_timings(dir / "whole" / "cells.csv"));
  for (const auto& c : enumerate_cells(spec)) {
    if (spec.scenarios[c.scenario].label == "missing") continue;  // optional, absent: no record
    const json a = read_complete_record(dir / "whole", c), b = read_complete_record(dir / "split", c);
    ASSERT_FALSE(a.is_null());
    ASSERT_FALSE(b.is_null());
    EXPECT_EQ(without_timings(a), without_timings(b)) << c.id;
  }
  // Resuming a finished sweep runs nothing and changes nothing.
  const RunResult third = run_experiment(spec, s2);
  EXPECT_EQ(third.ran, 0);
  EXPECT_EQ(third.resumed, 8);
  EXPECT_EQ(rows_without_timings(dir / "split" / "cells.csv"), rows_without_timings(dir / "whole" / "cells.csv"));
}

TEST(Runner, ACancelAfterTheLastCellInterruptsNothing) {
  // What `vfsd experiment` exits with (0, not 130) when a signal arrives once every cell is recorded; the
  // CLI test of that (Interrupt.SignalAfterTheLastCellExitsZero) depends on when the signal lands. The
  // missing optional scenario's cells come last here: they were taken for interrupted work.
  const fs::path dir = fresh_dir("late_cancel");
  const ExperimentSpec spec = tiny_spec(dir, R"(["vfsd","rest"])");
  RunnerSettings s = settings_for(dir / "out");
  int polls_after_all = 0;
  s.cancelled = [&] {
    const auto n = std::distance(fs::directory_iterator(dir / "out" / "cells"), fs::directory_iterator{});
    polls_after_all += n >= 8 ? 1 : 0;
    return n >= 8;
  };
  const RunResult r = run_experiment(spec, s);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.ran, 8);
  EXPECT_EQ(read_lines(dir / "out" / "cells.csv").size(), 9u);
  EXPECT_GT(polls_after_all, 0);  // the stop was asked for after the last cell
}

TEST(Runner, ResumeRebuildsTheCsvAndIgnoresIncompleteRecords) {
  const fs::path dir = fresh_dir("rebuild");
  const ExperimentSpec spec = tiny_spec(dir, R"(["rest"])");
  run_experiment(spec, settings_for(dir / "out"));
  const auto cells = enumerate_cells(spec);
  // A truncated CSV, a torn temporary file and an incomplete record, as a hard kill could leave.
  std::ofstream(dir / "out" / "cells.csv") << "index,id\n0,garb";
  std::ofstream(dir / "out" / "cells" / (cells[1].id + ".json.tmp.123")) << "{";
  std::ofstream(dir / "out" / "cells" / (cells[2].id + ".json")) << R"({"format":"vfsd-experiment-cell/1","complete":false})";
  RunnerSettings s = settings_for(dir / "out");
  s.resume = true;
  const RunResult r = run_experiment(spec, s);
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(read_lines(dir / "out" / "cells.csv").size(), 5u);  // header + 2 scenarios × 2 amounts
  EXPECT_FALSE(fs::exists(dir / "out" / "cells" / (cells[1].id + ".json.tmp.123")));
}

TEST(Runner, ShardsTogetherCoverTheSweep) {
  const fs::path dir = fresh_dir("shards");
  const ExperimentSpec spec = tiny_spec(dir, R"(["rest"])");
  int ran = 0;
  for (int i = 0; i < 3; ++i) {
    RunnerSettings s = settings_for(dir / ("s" + std::to_string(i)));
    s.shard = {i, 3};
    ran += run_experiment(spec, s).ran;
  }
  EXPECT_EQ(ran, 4);
}

// Shards run into separate folders (other machines), merged: the same records and rows as one run.
TEST(Runner, MergedShardsEqualOneRun) {
  const fs::path dir = fresh_dir("merge");
  const ExperimentSpec spec = tiny_spec(dir, R"(["vfsd","rest",{"name":"nope","optional":true}])");
  run_experiment(spec, settings_for(dir / "whole"));
  std::vector<fs::path> shards;
  for (int i = 0; i < 3; ++i) {
    shards.push_back(dir / ("s" + std::to_string(i)));
    RunnerSettings s = settings_for(shards.back());
    s.shard = {i, 3};
    run_experiment(spec, s);
  }
  const MergeResult m = merge_shards(spec, dir / "merged", shards);
  EXPECT_EQ(m.copied, 8);  // 2 scenarios × 2 methods × 2 amounts
  EXPECT_EQ(m.kept, 0);
  EXPECT_EQ(m.duplicates, 0);
  EXPECT_EQ(m.finished, 8);
  EXPECT_EQ(rows_without_timings(dir / "merged" / "cells.csv"), rows_without_timings(dir / "whole" / "cells.csv"));
  for (const auto& c : enumerate_cells(spec)) {
    const json a = read_complete_record(dir / "whole", c), b = read_complete_record(dir / "merged", c);
    EXPECT_EQ(a.is_null(), b.is_null()) << c.id;
    if (!a.is_null()) {
      EXPECT_EQ(without_timings(a), without_timings(b)) << c.id;
    }
  }
  // Merging again keeps what is there; a shard seen twice is counted, not copied.
  const MergeResult again = merge_shards(spec, dir / "merged", {shards[0], shards[0]});
  EXPECT_EQ(again.copied, 0);
  EXPECT_EQ(again.kept, 8);
  EXPECT_GT(again.duplicates, 0);
  EXPECT_EQ(again.finished, 8);
  // The expected count leaves out the missing optional scenario and the unknown optional method.
  EXPECT_EQ(available_cell_count(spec, settings_for(dir).make_method), 8);
  EXPECT_THROW(merge_shards(spec, dir / "merged", {dir / "no_such_folder"}), InvalidInput);
}

/// The message of the InvalidInput that `f` throws ("" when it throws none).
template <class F>
std::string invalid_input_of(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

/// Every record file's bytes under DIR/cells (to show a refused run changed nothing).
std::map<std::string, std::string> record_files(const fs::path& out) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(out / "cells")) {
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    m[e.path().filename().string()] = ss.str();
  }
  return m;
}

// A shard run, then the scenario's motion changed: resuming would mix cells of the old and the new
// angle in one summary. The run is refused naming the record and the cause; nothing is written.
TEST(Runner, ResumeRefusesRecordsOfAChangedScenario) {
  const fs::path dir = fresh_dir("stale_scenario");
  const ExperimentSpec spec = tiny_spec(dir, R"(["rest"])");
  RunnerSettings s = settings_for(dir / "out");
  s.shard = {1, 2};
  ASSERT_EQ(run_experiment(spec, s).ran, 2);
  const json rec = read_complete_record(dir / "out", enumerate_cells(spec)[1]);
  ASSERT_TRUE(rec.contains("inputs")) << rec.dump();
  EXPECT_EQ(rec["inputs"]["experiment"], "tiny");
  EXPECT_THAT(rec["inputs"]["scenario"].get<std::string>(), HasSubstr("fnv1a64:"));
  // Unchanged inputs resume as before.
  RunnerSettings r = settings_for(dir / "out");
  r.resume = true;
  r.shard = {1, 2};
  EXPECT_EQ(run_experiment(spec, r).resumed, 2);

  test::CylinderCase c;
  c.segments = 16;
  c.rings = 20;
  c.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":45})";
  std::ofstream(dir / "cyl.json") << test::cylinder_json(c);
  const auto before = record_files(dir / "out");
  r.shard = {0, 2};
  const std::string msg = invalid_input_of([&] { run_experiment(spec, r); });
  EXPECT_THAT(msg, HasSubstr((dir / "out" / "cells" / (enumerate_cells(spec)[1].id + ".json")).string() +
                             ": scenario file changed since it was recorded (pass a fresh -o folder or delete the record"));
  EXPECT_EQ(record_files(dir / "out"), before);
  // Without --resume the refusal says the records are not of this experiment's inputs.
  EXPECT_THAT(invalid_input_of([&] { run_experiment(spec, settings_for(dir / "out")); }),
              HasSubstr("already holds 2 finished cell records, 1 of them not of this experiment's inputs"));
}

// The entry's mesh override, the repetitions or the metrics changed: refused too, naming the key.
TEST(Runner, ResumeRefusesRecordsOfOtherInputs) {
  const fs::path dir = fresh_dir("stale_inputs");
  tiny_spec(dir, R"(["rest"])");
  const auto spec_with = [&](const std::string& mesh, int reps) {
    std::ofstream(dir / "m.json") << R"({"name":"m","scenarios":[{"file":"cyl.json","mesh":")" << mesh
                                  << R"("}],"methods":["rest"],"amounts":[1],"repetitions":)" << reps << "}";
    return load_experiment(dir / "m.json");
  };
  const ExperimentSpec first = spec_with("builtin:cylinder?segments=16&rings=20", 1);
  run_experiment(first, settings_for(dir / "out"));
  RunnerSettings r = settings_for(dir / "out");
  r.resume = true;
  EXPECT_EQ(run_experiment(first, r).resumed, 1);
  EXPECT_THAT(invalid_input_of([&] { run_experiment(spec_with("builtin:cylinder?segments=24&rings=20", 1), r); }),
              HasSubstr("mesh changed since it was recorded"));
  EXPECT_THAT(invalid_input_of([&] { run_experiment(spec_with("builtin:cylinder?segments=16&rings=20", 2), r); }),
              HasSubstr("repetitions changed since it was recorded (1 then, 2 now)"));
  RunnerSettings steps = r;
  steps.method_settings = {{"steps", 8}};
  EXPECT_THAT(invalid_input_of([&] { run_experiment(first, steps); }), HasSubstr("method_settings changed"));
}

// Another experiment's folder copied and resumed into, or merged: its records are refused, not imported.
TEST(Runner, ForeignRecordsAreRefusedByResumeAndMerge) {
  const fs::path dir = fresh_dir("foreign");
  const ExperimentSpec spec = tiny_spec(dir, R"(["rest"])");
  std::string text = R"({"name":"other","scenarios":["cyl.json","cyl_y.json"],"methods":["rest"],"amounts":[0.5,1],
      "repetitions":2,"metrics":["volume"]})";
  std::ofstream(dir / "other.json") << text;
  const ExperimentSpec other = load_experiment(dir / "other.json");
  run_experiment(other, settings_for(dir / "theirs"));
  fs::copy(dir / "theirs", dir / "copy", fs::copy_options::recursive);
  RunnerSettings r = settings_for(dir / "copy");
  r.resume = true;
  EXPECT_THAT(invalid_input_of([&] { run_experiment(spec, r); }),
              HasSubstr("recorded by experiment \"other\", not by \"tiny\" (pass a fresh -o folder or delete the "
                        "record; 3 more records there differ too)"));
  EXPECT_THAT(invalid_input_of([&] { run_experiment(spec, settings_for(dir / "copy")); }),
              HasSubstr("4 of them not of this experiment's inputs"));
  EXPECT_THAT(invalid_input_of([&] { merge_shards(spec, dir / "merged", {dir / "theirs"}); }),
              HasSubstr("recorded by experiment \"other\""));
  EXPECT_FALSE(fs::exists(dir / "merged" / "cells"));  // nothing copied
}

// A record written before records held their inputs cannot be checked: refused, saying so.
TEST(Runner, RecordsWithoutInputsAreRefused) {
  const fs::path dir = fresh_dir("no_inputs");
  const ExperimentSpec spec = tiny_spec(dir, R"(["rest"])");
  run_experiment(spec, settings_for(dir / "out"));
  const Cell c = enumerate_cells(spec)[0];
  json rec = read_complete_record(dir / "out", c);
  rec.erase("inputs");
  std::ofstream(record_path(dir / "out", c)) << rec.dump();
  RunnerSettings r = settings_for(dir / "out");
  r.resume = true;
  EXPECT_THAT(invalid_input_of([&] { run_experiment(spec, r); }), HasSubstr("recorded without \"inputs\""));
  EXPECT_THAT(invalid_input_of([&] { merge_shards(spec, dir / "merged", {dir / "out"}); }),
              HasSubstr(record_path(dir / "out", c).string() + ": recorded without \"inputs\""));
}

}  // namespace
}  // namespace vfsd::sweep
