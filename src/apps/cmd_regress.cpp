// vfsd regress SUITE.json [-o DIR] [--update] [--junit OUT.xml] [--fail-on-speed R] [-j N]
// Runs the suite's experiment on the experiment runner (sweep/runner.h; the fingerprint of every
// result is taken in its on_result hook), compares every case with its golden record
// (sweep/regression.h) and prints the table. Exit 0 when nothing is worse, 1 on any regression,
// 2 on bad input (a corrupt or missing golden record names its path). --update rewrites the golden
// records and prints what changed (docs/design.md "Regression suites").
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>

#include "apps/command.h"
#include "apps/stop_signal.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/progress.h"
#include "core/json_path.h"
#include "methods/method_registry.h"
#include "sweep/cells.h"
#include "sweep/regression.h"
#include "sweep/regression_suite.h"
#include "sweep/reports.h"
#include "sweep/runner.h"

namespace vfsd::app {

namespace {

struct RegressOptions {
  std::string file;
  std::string output;
  std::string junit;
  bool update = false;
  double fail_on_speed = 0.0;
  int threads = 0;
  bool quiet = false;
};

/// The time a cell's result costs: prepare() plus the median deform(), or nullopt. (Deform alone
/// would make a prefactored linear solve look free.)
std::optional<double> deform_ms(const nlohmann::json& record) {
  const nlohmann::json* d = json_at_path(record, "timing.deform_ms.median");
  const nlohmann::json* s = json_at_path(record, "timing.setup_ms");
  if (!d || !d->is_number() || !s || !s->is_number() || d->get<double>() + s->get<double>() <= 0) return std::nullopt;
  return d->get<double>() + s->get<double>();
}

int run_regress(const RegressOptions& opt) {
  using namespace vfsd::sweep;
  namespace fs = std::filesystem;
  const RegressionSuite suite = load_suite(opt.file);
  const ExperimentSpec& spec = suite.experiment;
  VFSD_CHECK(opt.fail_on_speed == 0.0 || opt.fail_on_speed > 1.0, "--fail-on-speed ", opt.fail_on_speed,
             ": must be a ratio > 1 (e.g. 2: fail when a case is twice as slow, relative to the reference, as golden)");
  fs::path dir = opt.output;
  if (dir.empty()) dir = spec.output ? *spec.output : fs::path("results/regression") / suite.name;

  const int threads = opt.threads;
  const MethodFactory make_method = [threads](const std::string& name) {
    MethodOptions mo;
    mo.threads = threads;
    return make_deformer(name, mo);
  };
  const std::vector<Cell> cells = enumerate_cells(spec);

  // The golden records, read before anything runs: a missing or corrupt one is bad input (exit 2). An
  // optional entry (e.g. the GLSL backend) without one is reported as skipped; --update records it.
  std::map<int, CaseState> golden;
  std::map<int, std::string> no_golden;
  for (const Cell& c : cells) {
    const fs::path path = suite.golden_dir / (case_id(c) + ".json");
    const bool optional = spec.methods[static_cast<std::size_t>(c.method)].optional ||
                          spec.scenarios[static_cast<std::size_t>(c.scenario)].optional;
    if (!fs::exists(path) && (opt.update || optional)) {
      no_golden[c.index] = path.string() + ": no golden record (vfsd regress SUITE --update records it)";
      continue;
    }
    if (!opt.update) {
      golden.emplace(c.index, read_golden(path));
      continue;
    }
    try {  // --update replaces a corrupt record; the table then has nothing to compare it with
      golden.emplace(c.index, read_golden(path));
    } catch (const InvalidInput& e) {
      no_golden[c.index] = e.what();
    }
  }

  // The run folder holds this run's records only: earlier records of the suite's cells are removed.
  for (const Cell& c : cells) {
    std::error_code ec;
    fs::remove(record_path(dir, c), ec);
  }
  std::map<int, Fingerprint> fingerprints;
  const int samples = suite.fingerprint_samples;
  install_stop_handlers();
  RunnerSettings rs;
  rs.output_dir = dir;
  rs.make_method = make_method;
  rs.on_result = [&](const Cell& cell, const Problem& problem, const std::string&, const DeformResult& result,
                     const Problem& prepared) {
    // A refining method (vfsd-refined) appends vertices after the original ones, and how many depends on
    // floating-point marking (SIMD target): the fingerprint samples the original vertices only, so a
    // different refinement shows as a distance, not as a different sample.
    const int original = prepared.rest.num_vertices();
    std::vector<int> support;
    for (int v : problem.regions.vertices(Region::Support))
      if (v < original) support.push_back(v);
    fingerprints[cell.index] = make_fingerprint(problem.rest.V.topRows(original), result.positions.topRows(original),
                                                support, samples);
  };
  rs.cancelled = [] { return stop_signal() != 0; };
  rs.log = opt.quiet ? nullptr : &std::cerr;
  rs.tty_progress = progress_on_terminal();
  rs.build_type = compiled_build_type();
  const RunResult run = run_experiment(spec, rs);
  if (run.interrupted || stop_signal() != 0) {
    std::cerr << "vfsd regress: interrupted; nothing compared or updated\n";
    return stopped_exit_code();
  }
  write_reports(spec, dir, available_cell_count(spec, make_method));

  // The speed reference: the first cell that matches "speed_reference" (or the first cell) and ran.
  std::map<int, nlohmann::json> records;
  for (const Cell& c : cells) {
    nlohmann::json r = read_complete_record(dir, c);
    if (!r.is_null()) records.emplace(c.index, std::move(r));
  }
  std::optional<double> reference_ms;
  std::string reference_id = "(none)";
  for (const Cell& c : cells) {
    const auto& e = spec.scenarios[static_cast<std::size_t>(c.scenario)];
    const auto& m = spec.methods[static_cast<std::size_t>(c.method)];
    if ((suite.reference_scenario && e.label != *suite.reference_scenario) ||
        (suite.reference_method && m.name != *suite.reference_method) ||
        (suite.reference_amount && c.amount != *suite.reference_amount) || !records.count(c.index))
      continue;
    reference_ms = deform_ms(records[c.index]);
    reference_id = case_id(c);
    break;
  }

  std::vector<CaseReport> reports;
  std::vector<std::pair<fs::path, CaseState>> states;
  for (const Cell& c : cells) {
    CaseReport rep;
    rep.id = case_id(c);
    rep.scenario = spec.scenarios[static_cast<std::size_t>(c.scenario)].label;
    rep.method = spec.methods[static_cast<std::size_t>(c.method)].name;
    rep.amount = c.amount;
    const auto rec = records.find(c.index);
    if (rec == records.end()) {
      rep.skipped = true;
      rep.skip_reason = "not run here (optional method or scenario unavailable)";
      reports.push_back(rep);
      continue;
    }
    std::optional<double> ratio;
    if (const auto ms = deform_ms(rec->second); ms && reference_ms && rec->second.value("status", "") == "ok")
      ratio = *ms / *reference_ms;
    const auto fp = fingerprints.find(c.index);
    CaseState now = case_state(rec->second, rep.id,
                               fp == fingerprints.end() ? std::nullopt : std::optional<Fingerprint>(fp->second), ratio);
    states.emplace_back(suite.golden_dir / (rep.id + ".json"), now);
    const auto g = golden.find(c.index);
    if (g == golden.end()) {
      rep.skipped = true;
      rep.skip_reason = no_golden[c.index];
      reports.push_back(rep);
      continue;
    }
    const std::optional<double> fail_on_speed =
        opt.fail_on_speed > 0 ? std::optional<double>(opt.fail_on_speed) : std::nullopt;
    CaseReport checked = check_case(now, g->second, suite.properties_of(rep.scenario, rep.method, c.amount),
                                    fail_on_speed);
    reports.push_back(std::move(checked));
  }

  const std::string table = format_report(reports);
  std::cout << "vfsd regress: " << suite.name << " (" << opt.file << "), golden " << suite.golden_dir.string()
            << ", speed reference " << reference_id << "\n"
            << table;
  write_text_atomically(dir / "regression.txt", table);
  if (!opt.junit.empty()) write_text_atomically(opt.junit, junit_xml(suite.name, reports, run.elapsed_s));
  if (!opt.quiet)
    std::cerr << "vfsd regress: " << run.ran << " cells run in " << run.elapsed_s << " s; records in "
              << dir.string() << (opt.junit.empty() ? "" : ", JUnit XML " + opt.junit) << "\n";

  if (opt.update) {
    int changed = 0;
    for (const auto& [path, state] : states) {
      std::optional<CaseState> old;
      std::error_code ec;
      if (fs::exists(path, ec)) {
        try {
          old = read_golden(path);
        } catch (const InvalidInput&) {
          // A corrupt record is replaced; it is reported as new.
        }
      }
      const std::vector<std::string> changes = golden_changes(old, state);
      write_golden(path, state);
      if (changes.empty()) continue;
      ++changed;
      std::cout << "updated " << path.string() << ":";
      for (const auto& line : changes) std::cout << "\n    " << line;
      std::cout << "\n";
    }
    std::cout << "vfsd regress: --update wrote " << states.size() << " golden records (" << changed
              << " changed) in " << suite.golden_dir.string() << "\n";
    return static_cast<int>(kOk);
  }
  const bool regressed = std::any_of(reports.begin(), reports.end(), [](const CaseReport& r) { return r.regressed(); });
  return regressed ? static_cast<int>(kWorkFailed) : static_cast<int>(kOk);
}

}  // namespace

Command add_regress_command(CLI::App& root) {
  auto opt = std::make_shared<RegressOptions>();
  CLI::App* app = root.add_subcommand(
      "regress", "Run a regression suite and compare every case with its golden record (exit 1 on a regression)");
  app->add_option("suite", opt->file, "regression suite JSON file")->required();
  app->add_option("--output,-o", opt->output,
                  "run folder (default: the experiment's \"output\", else results/regression/<suite name>)");
  app->add_flag("--update", opt->update, "rewrite the golden records with this run's results and print what changed");
  app->add_option("--junit", opt->junit, "write JUnit XML (one testcase per case) to this file");
  app->add_option("--fail-on-speed", opt->fail_on_speed,
                  "fail a case whose time ratio to the reference cell grew by more than this factor vs golden");
  app->add_option("--threads,-j", opt->threads, "worker threads (0 = all)")->capture_default_str()->check(non_negative());
  app->add_flag("--quiet,-q", opt->quiet, "no progress output");
  return {app, [opt] { return run_regress(*opt); }};
}

}  // namespace vfsd::app
