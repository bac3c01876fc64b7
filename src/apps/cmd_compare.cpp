// vfsd compare SCENARIO [--methods a,b,..] [--amounts 0.25,0.5,1] [--metrics a,b] [--threads N] -o DIR [--resume]
// A one-scenario experiment on the experiment runner: every method at every amount, one table on
// stdout with the metric registry's columns; DIR holds what `vfsd experiment` writes (cells/<id>.json
// records with the reports, cells.csv, summary.md) and the deformed mesh of every cell that passed the
// failure policy, DIR/<method>_<amount>.off. A cell that fails shows its error in its row, the others
// still run, and the exit code is then 1.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <type_traits>

#include "apps/command.h"
#include "core/errors.h"
#include "core/progress.h"
#include "core/json_path.h"
#include "sweep/reports.h"
#include "sweep/runner.h"
#include "mesh/io.h"
#include "methods/method_registry.h"
#include "metrics/metric_registry.h"

namespace vfsd::app {

namespace {

struct CompareOptions {
  std::string scenario;
  std::vector<std::string> methods;
  std::vector<double> amounts = {0.25, 0.5, 1.0};
  std::vector<std::string> metrics = default_metric_names();
  int threads = 0;
  int steps = 0;
  std::string output;
  bool resume = false;
};

std::string amount_tag(double a) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", a);
  return buf;
}

std::string cell_text(const nlohmann::json* v) {
  if (!v || !v->is_number()) return "n/a";
  char buf[48];
  if (v->is_number_integer())
    std::snprintf(buf, sizeof buf, "%lld", v->get<long long>());
  else
    std::snprintf(buf, sizeof buf, "%.4g", v->get<double>());
  return buf;
}

/// Refuses what the experiment parser refuses in a list: an empty value (CLI11 reads `--amounts ''`
/// as 0) and a repeated one (its cells would run twice and overwrite each other's mesh).
template <class T>
void require_distinct(const CLI::Option* option, const std::vector<T>& values, const char* what) {
  const std::string name = option->get_name();
  for (const std::string& raw : option->results())
    VFSD_CHECK(raw.find_first_not_of(" \t") != std::string::npos, name, ": empty value (give at least one ", what,
               ")");
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (values[i] == values[k]) {
        if constexpr (std::is_same_v<T, std::string>)
          VFSD_THROW(InvalidInput, name, ": duplicate ", what, " '", values[i], "'");
        else
          VFSD_THROW(InvalidInput, name, ": duplicate ", what, " ", values[i]);
      }
}

/// The one-scenario experiment of the options.
sweep::ExperimentSpec compare_spec(const CompareOptions& o) {
  sweep::ExperimentSpec spec;
  spec.name = "compare";
  spec.source = o.scenario;
  sweep::ScenarioEntry entry;
  entry.file = o.scenario;
  entry.label = std::filesystem::path(o.scenario).stem().string();
  spec.scenarios.push_back(entry);
  for (const auto& m : o.methods.empty() ? method_names() : o.methods) spec.methods.push_back({m, false});
  spec.amounts = o.amounts;
  spec.repetitions = 1;
  spec.metrics = o.metrics;
  return spec;
}

/// The table of the records: one row per cell, the metric columns of the computed metrics.
std::string compare_table(const sweep::ExperimentSpec& spec, const std::vector<nlohmann::json>& records) {
  std::vector<MetricColumn> cols;
  for (const Metric& m : metric_registry())
    if (m.selected_by(spec.metrics)) cols.insert(cols.end(), m.columns.begin(), m.columns.end());
  std::ostringstream out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-18s %6s", "method", "amount");
  out << buf;
  for (const auto& c : cols) {
    std::snprintf(buf, sizeof buf, " %*s", static_cast<int>(std::max<std::size_t>(10, c.header.size())),
                  c.header.c_str());
    out << buf;
  }
  out << "   setup ms   frame ms\n";
  for (const auto& r : records) {
    std::snprintf(buf, sizeof buf, "%-18s %6s", r["cell"]["method"].get<std::string>().c_str(),
                  amount_tag(r["cell"]["amount"].get<double>()).c_str());
    out << buf;
    if (r.contains("report")) {
      for (const auto& c : cols) {
        std::snprintf(buf, sizeof buf, " %*s", static_cast<int>(std::max<std::size_t>(10, c.header.size())),
                      cell_text(json_at_path(r["report"]["metrics"], c.key)).c_str());
        out << buf;
      }
      std::snprintf(buf, sizeof buf, " %10s %10s", cell_text(json_at_path(r, "timing.setup_ms")).c_str(),
                    cell_text(json_at_path(r, "timing.deform_ms.median")).c_str());
      out << buf;
    }
    if (r["status"] != "ok") out << "  FAILED: " << r["error"].get<std::string>();
    out << "\n";
  }
  return out.str();
}

}  // namespace

Command add_compare_command(CLI::App& root) {
  auto opt = std::make_shared<CompareOptions>();
  CLI::App* app = root.add_subcommand("compare", "Run every method on one scenario and compare them in one table");
  app->add_option("scenario", opt->scenario, "scenario JSON file")->required();
  CLI::Option* methods =
      app->add_option("--methods", opt->methods, "comma-separated methods (default: all of this build)")->delimiter(',');
  CLI::Option* amounts = app->add_option("--amounts", opt->amounts, "comma-separated amounts λ of the motion")
                             ->delimiter(',')
                             ->capture_default_str();
  app->add_option("--metrics", opt->metrics, "comma-separated metrics (registry names)")
      ->delimiter(',')
      ->capture_default_str();
  app->add_option("--threads,-j", opt->threads, "worker threads (0 = all)")->capture_default_str()->check(non_negative());
  app->add_option("--steps", opt->steps, "kelvinlet: sub-steps per unit amount (0 = its default)")
      ->capture_default_str()
      ->check(non_negative());
  app->add_option("--output,-o", opt->output, "output folder (created if missing)")->required();
  app->add_flag("--resume", opt->resume, "keep the cells DIR already holds and run the rest");
  return {app, [opt, methods, amounts] {
            require_distinct(amounts, opt->amounts, "amount");
            // By registered name: an alias ("kelvinlets") is the same method.
            std::vector<std::string> canonical;
            for (const auto& m : opt->methods) canonical.push_back(sweep::canonical_method_name(m));
            require_distinct(methods, canonical, "method");
            VFSD_CHECK(!opt->amounts.empty(), "--amounts: at least one amount");
            for (double a : opt->amounts) VFSD_CHECK(std::isfinite(a), "--amounts: must be finite, got ", a);
            require_known_metrics(opt->metrics, "--metrics");
            MethodOptions mo;
            mo.threads = opt->threads;
            mo.steps = opt->steps;
            // Unknown names are bad usage (exit 2), before any work.
            for (const auto& m : opt->methods) make_deformer(m, mo);
            VFSD_CHECK(std::filesystem::is_regular_file(opt->scenario), opt->scenario, ": no such scenario file");
            const sweep::ExperimentSpec spec = compare_spec(*opt);
            const std::filesystem::path dir(opt->output);
            sweep::RunnerSettings rs;
            rs.output_dir = dir;
            rs.resume = opt->resume;
            rs.make_method = [mo](const std::string& name) { return make_deformer(name, mo); };
            rs.on_result = [&dir](const sweep::Cell& cell, const Problem& problem, const std::string& method,
                                  const DeformResult& result, const Problem& prepared) {
              const std::string name = method + "_" + amount_tag(cell.amount) + ".off";
              write_mesh(dir / name, Mesh{result.positions, problem.rest.F});
              // A method that changes the mesh (vfsd-refined): its rest mesh too, for `vfsd render --rest-mesh`.
              if (&problem != &prepared) write_mesh(dir / (method + "_rest.off"), problem.rest);
            };
            rs.build_type = sweep::compiled_build_type();
            // --steps changes kelvinlet's results: a --resume with other steps must not reuse the cells.
            rs.method_settings = {{"steps", opt->steps}};
            // The cell count and ETA on a terminal only; the table below is the command's output.
            if (progress_on_terminal()) {
              rs.log = &std::cerr;
              rs.tty_progress = true;
            }
            const sweep::RunResult r = sweep::run_experiment(spec, rs);
            const auto records = sweep::load_records(spec, dir);
            sweep::write_reports(spec, dir, r.total + r.resumed);
            const auto& problem_row = records.empty() ? nlohmann::json() : records.front();
            std::cout << spec.scenarios.front().label;
            if (problem_row.contains("report"))
              std::cout << ": " << problem_row["report"]["vertices"] << " vertices, " << problem_row["report"]["faces"]
                        << " faces, support " << problem_row["report"]["regions"]["support"];
            std::cout << "\n" << compare_table(spec, records);
            std::cout << "wrote " << (dir / "cells.csv").string() << ", the cell records in "
                      << (dir / "cells").string() << " and one mesh per cell that passed\n";
            int failed = 0;
            for (const auto& rec : records) failed += rec["status"] != "ok";
            return static_cast<int>(failed > 0 ? kWorkFailed : kOk);
          }};
}

}  // namespace vfsd::app
