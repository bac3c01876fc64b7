// A killed `vfsd experiment` run (issue 9, point 4): SIGINT/SIGTERM keep every finished cell, leave
// no partial file, exit 130/143; --resume then ends with the rows of an uninterrupted run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "sweep/cells.h"
#include "sweep/test_helpers.h"
#include "support/scenarios.h"

namespace vfsd::sweep {
namespace {

namespace fs = std::filesystem;

#ifdef VFSD_BINARY

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vfsd_exp_kill_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The tiny cylinder (16 × 20) of these tests' scenarios.
test::CylinderCase tiny_cylinder() {
  test::CylinderCase c;
  c.segments = 16;
  c.rings = 20;
  return c;
}

/// DIR/a.json (the tiny cylinder) and DIR/e.json (`experiment`, which names a.json); returns e.json.
fs::path write_tiny_experiment(const fs::path& dir, const std::string& experiment) {
  std::ofstream(dir / "a.json") << test::cylinder_json(tiny_cylinder());
  std::ofstream(dir / "e.json") << experiment;
  return dir / "e.json";
}

/// 3 tiny cylinders × vfsd × 8 amounts, 2 repetitions: ~24 cells of a few tens of ms each.
fs::path write_experiment(const fs::path& dir) {
  test::CylinderCase c = tiny_cylinder();
  std::ofstream(dir / "a.json") << test::cylinder_json(c);
  c.motion = R"({"type":"rotate","axis":[0,1,0],"angle_deg":60})";
  std::ofstream(dir / "b.json") << test::cylinder_json(c);
  c.motion = R"({"type":"twist","angle_deg":90})";
  std::ofstream(dir / "c.json") << test::cylinder_json(c);
  std::ofstream(dir / "e.json") << R"({"name":"kill","scenarios":["a.json","b.json","c.json"],"methods":["vfsd"],
      "amounts":{"from":0.125,"to":1,"steps":7},"repetitions":2,"metrics":["volume"]})";
  return dir / "e.json";
}

/// Starts vfsd with `args` (CI set: no progress line); returns its pid.
pid_t spawn_vfsd(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    static std::string bin = VFSD_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::setenv("CI", "1", 1);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Runs vfsd with `args`; when `signal_after` > 0, sends `sig` once that many records exist.
int run_vfsd(const std::vector<std::string>& args, const fs::path& out, int signal_after = 0, int sig = SIGINT) {
  const pid_t pid = spawn_vfsd(args);
  if (signal_after > 0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      std::error_code ec;
      int n = 0;
      for (const auto& e : fs::directory_iterator(out / "cells", ec))
        if (e.path().extension() == ".json" && e.path().filename().string().find(".tmp.") == std::string::npos) ++n;
      if (n >= signal_after) break;
      int status;
      if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::kill(pid, sig);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

void expect_no_partial_files(const fs::path& out, const ExperimentSpec& spec, int* records) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  for (const auto& c : enumerate_cells(spec)) {
    const fs::path p = record_path(out, c);
    if (!fs::exists(p)) continue;
    EXPECT_FALSE(read_complete_record(out, c).is_null()) << "incomplete record " << p;
    ++n;
  }
  // Every finished cell has its row, and only those.
  EXPECT_EQ(read_lines(out / "cells.csv").size(), static_cast<std::size_t>(n) + 1);
  *records = n;
}

void kill_and_resume(int sig, int expected_code) {
  const fs::path dir = fresh_dir(sig == SIGINT ? "int" : "term");
  const fs::path file = write_experiment(dir);
  const ExperimentSpec spec = load_experiment(file);
  const int total = static_cast<int>(enumerate_cells(spec).size());

  ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "whole").string(), "--allow-debug", "-q"}, dir / "whole"), 0);

  const fs::path out = dir / "split";
  const int code = run_vfsd({"experiment", file.string(), "-o", out.string(), "--allow-debug", "-q"}, out, 3, sig);
  EXPECT_EQ(code, expected_code);
  int records = 0;
  expect_no_partial_files(out, spec, &records);
  EXPECT_GE(records, 3);
  EXPECT_LT(records, total) << "the run finished before the signal; make the sweep longer";
  EXPECT_TRUE(fs::exists(out / "summary.md"));

  ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", out.string(), "--resume", "--allow-debug", "-q"}, out), 0);
  expect_no_partial_files(out, spec, &records);
  EXPECT_EQ(records, total);
  EXPECT_EQ(rows_without_timings(out / "cells.csv"), rows_without_timings(dir / "whole" / "cells.csv"));
}

TEST(Interrupt, SigintKeepsFinishedCellsAndResumeCompletes) { kill_and_resume(SIGINT, 130); }
TEST(Interrupt, SigtermKeepsFinishedCellsAndResumeCompletes) { kill_and_resume(SIGTERM, 143); }

// SIGINT once the last cell's record exists (while its row and the reports are written): every cell
// ran, so exit 0, as the final line says, not 130. The record is polled without sleeping so that the
// signal lands well before the exit; a child that already exited ignores it (exit 0 either way).
TEST(Interrupt, SignalAfterTheLastCellExitsZero) {
  const fs::path dir = fresh_dir("late");
  write_tiny_experiment(dir, R"({"name":"late","scenarios":["a.json"],"methods":["vfsd"],"amounts":[1],
      "repetitions":1,"metrics":["volume"]})");
  const fs::path out = dir / "o";
  const fs::path last = out / "cells" / "0000-a-vfsd-a1.0000.json";
  const pid_t pid = spawn_vfsd({"experiment", (dir / "e.json").string(), "-o", out.string(), "--allow-debug", "-q"});
  int status = 0;
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(last) && std::chrono::steady_clock::now() < deadline)
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
  ASSERT_FALSE(exited) << "vfsd exited before its record existed";
  ::kill(pid, SIGINT);
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_FALSE(read_complete_record(out, enumerate_cells(load_experiment(dir / "e.json"))[0]).is_null());
}

TEST(Interrupt, ExistingFolderWithoutResumeIsRefused) {
  const fs::path dir = fresh_dir("refuse");
  const fs::path file = write_experiment(dir);
  ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "o").string(), "--allow-debug", "-q", "--shard", "0/12"}, dir / "o"), 0);
  EXPECT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "o").string(), "--allow-debug", "-q", "--shard", "0/12"}, dir / "o"), 2);
  EXPECT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "o").string(), "--shard", "12/12"}, dir / "o"), 2);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Two shards on "two machines", then `--merge`: the rows of one run and a summary without "Partial"
// (a shard's own summary says Partial: it holds half the cells).
TEST(Cli, MergedShardsGiveTheWholeSweep) {
  const fs::path dir = fresh_dir("merge");
  const fs::path file = write_experiment(dir);
  const ExperimentSpec spec = load_experiment(file);
  ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "whole").string(), "--allow-debug", "-q"}, dir / "whole"), 0);
  for (const char* s : {"0/2", "1/2"})
    ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / (std::string("s") + s[0])).string(), "--shard", s,
                        "--allow-debug", "-q"},
                       dir), 0);
  EXPECT_NE(slurp(dir / "s0" / "summary.md").find("**Partial:**"), std::string::npos);
  ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "m").string(), "--merge", (dir / "s0").string(),
                      (dir / "s1").string()},
                     dir), 0);
  EXPECT_EQ(rows_without_timings(dir / "m" / "cells.csv"), rows_without_timings(dir / "whole" / "cells.csv"));
  EXPECT_EQ(slurp(dir / "m" / "summary.md").find("**Partial:**"), std::string::npos);
  EXPECT_EQ(slurp(dir / "whole" / "summary.md").find("**Partial:**"), std::string::npos);
  // --report-only on the whole folder counts the same cells (no false "Partial").
  ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "whole").string(), "--report-only"}, dir), 0);
  EXPECT_EQ(slurp(dir / "whole" / "summary.md").find("**Partial:**"), std::string::npos);
  EXPECT_EQ(run_vfsd({"experiment", file.string(), "-o", (dir / "m").string(), "--merge", (dir / "nope").string()}, dir), 2);
}

/// Runs vfsd with `args`, returning its exit code and its stderr + stdout.
std::pair<int, std::string> run_vfsd_output(const std::string& args) {
  const std::string cmd = std::string(VFSD_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (size_t n; p && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = p ? ::pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A shard run, the scenario's motion changed, then --resume: exit 2 naming the stale record (the old
// cells are not mixed with new ones). Another experiment's folder: --merge refuses it the same way.
TEST(Cli, ResumeAndMergeRefuseStaleOrForeignRecords) {
  const fs::path dir = fresh_dir("stale");
  const fs::path file = write_experiment(dir);
  const std::string out = (dir / "o").string();
  ASSERT_EQ(run_vfsd({"experiment", file.string(), "-o", out, "--shard", "0/12", "--allow-debug", "-q"}, dir / "o"), 0);
  test::CylinderCase c = tiny_cylinder();
  c.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":45})";
  std::ofstream(dir / "a.json") << test::cylinder_json(c);
  const auto [code, msg] =
      run_vfsd_output("experiment " + file.string() + " -o " + out + " --shard 1/12 --resume --allow-debug -q");
  EXPECT_EQ(code, 2) << msg;
  EXPECT_THAT(msg, ::testing::HasSubstr("cells/0000-a-vfsd-a0.1250.json: scenario file changed since it was recorded"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  // --report-only would have reported the 90° records as this 45° scenario's.
  const auto [rcode, rmsg] = run_vfsd_output("experiment " + file.string() + " -o " + out + " --report-only");
  EXPECT_EQ(rcode, 2) << rmsg;
  EXPECT_THAT(rmsg, ::testing::HasSubstr("scenario file changed since it was recorded"));

  std::ofstream(dir / "other.json") << R"({"name":"other","scenarios":["b.json"],"methods":["vfsd"],"amounts":[1],
      "repetitions":1,"metrics":["volume"]})";
  const fs::path theirs = dir / "theirs";
  ASSERT_EQ(run_vfsd({"experiment", (dir / "other.json").string(), "-o", theirs.string(), "--allow-debug", "-q"}, theirs), 0);
  std::ofstream(dir / "mine.json") << R"({"name":"mine","scenarios":["b.json"],"methods":["vfsd"],"amounts":[1],
      "repetitions":1,"metrics":["volume"]})";
  const auto [mcode, mmsg] =
      run_vfsd_output("experiment " + (dir / "mine.json").string() + " -o " + (dir / "m").string() + " --merge " +
                      theirs.string());
  EXPECT_EQ(mcode, 2) << mmsg;
  EXPECT_THAT(mmsg, ::testing::HasSubstr("recorded by experiment \"other\", not by \"mine\""));
  EXPECT_FALSE(fs::exists(dir / "m" / "cells" / "0000-b-vfsd-a1.0000.json"));
}

// The accuracy gate of issue 8: "reference_error" gives VFSD cells their RK4 deviation (relative to the
// diagonal) and leaves the column empty for a baseline.
TEST(Cli, ReferenceErrorColumn) {
  const fs::path dir = fresh_dir("reference_error");
  write_tiny_experiment(dir, R"({"name":"acc","scenarios":["a.json"],
      "methods":["vfsd",{"name":"membrane","optional":true}],"amounts":[1],"repetitions":1,
      "metrics":["volume","reference_error"]})");
  ASSERT_EQ(run_vfsd({"experiment", (dir / "e.json").string(), "-o", (dir / "out").string(), "--allow-debug", "-q"},
                     dir / "out"), 0);
  std::ifstream in(dir / "out" / "cells.csv");
  std::string header, row;
  std::getline(in, header);
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  const auto names = split(header);
  const auto at = [&](const char* name) {
    return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  ASSERT_LT(at("reference_error"), names.size());
  int rows = 0;
  while (std::getline(in, row)) {
    const auto cells = split(row);
    ASSERT_EQ(cells.size(), names.size()) << row;
    ++rows;
    if (cells[at("method")] == "vfsd") {
      const double e = std::stod(cells[at("reference_error")]);
      EXPECT_GT(e, 0.0);
      EXPECT_LT(e, 1e-4);  // default tolerance 1e-7 on a coarse cylinder: about 1e-5
    } else {
      EXPECT_EQ(cells[at("reference_error")], "") << cells[at("method")];
    }
  }
  EXPECT_GE(rows, 1);
}

#else
TEST(Interrupt, NeedsTheVfsdBinary) { GTEST_SKIP() << "built without the vfsd tool"; }
#endif

}  // namespace
}  // namespace vfsd::sweep
