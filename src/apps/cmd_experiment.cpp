// vfsd experiment EXPERIMENT.json -o DIR [--shard i/n] [--resume] [--threads N] [--report-only]
// A sweep over (scenario, method, amount) cells: one JSON record and one CSV row per cell as soon as
// it finishes, summary.md (and table1.md / scaling.md when the file asks) at the end. SIGINT/SIGTERM
// stop after the running cell is either recorded or discarded; exit code 130/143. Exit 1 when a cell
// failed (--allow-failures: 0).
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "apps/stop_signal.h"
#include "core/errors.h"
#include "core/progress.h"
#include "sweep/cells.h"
#include "sweep/experiment_spec.h"
#include "sweep/reports.h"
#include "sweep/runner.h"
#include "methods/method_registry.h"

namespace vfsd::app {

namespace {

struct ExperimentOptions {
  std::string file;
  std::string output;
  std::string shard = "0/1";
  bool resume = false;
  int threads = 0;
  bool report_only = false;
  std::vector<std::string> merge;
  bool allow_debug = false;
  bool quiet = false;
  bool allow_failures = false;
};

}  // namespace

Command add_experiment_command(CLI::App& root) {
  auto opt = std::make_shared<ExperimentOptions>();
  CLI::App* app = root.add_subcommand("experiment", "Run a sweep of (scenario, method, amount) cells; CSV + JSON + summary");
  app->add_option("experiment", opt->file, "experiment JSON file")->required();
  app->add_option("--output,-o", opt->output, "output folder (default: the file's \"output\")");
  app->add_option("--shard", opt->shard, "run the cells with index ≡ i (mod n)")->capture_default_str();
  app->add_flag("--resume", opt->resume, "skip cells whose record is complete and finish the sweep");
  app->add_option("--threads,-j", opt->threads, "worker threads (0 = all)")->capture_default_str()->check(non_negative());
  app->add_flag("--report-only", opt->report_only, "only (re)write summary.md and the file's reports from the records");
  app->add_option("--merge", opt->merge,
                  "gather the records of these shard output folders into -o DIR, rebuild cells.csv and the reports")
      ->expected(1, -1);
  app->add_flag("--allow-debug", opt->allow_debug, "run on a Debug build anyway (timings are then meaningless)");
  app->add_flag("--quiet,-q", opt->quiet, "no progress output");
  app->add_flag("--allow-failures", opt->allow_failures,
                "exit 0 even when cells failed (they are recorded with their error either way)");
  return {app, [opt] {
            using namespace vfsd::sweep;
            const ExperimentSpec spec = load_experiment(opt->file);
            const Shard shard = parse_shard(opt->shard);
            std::filesystem::path dir = opt->output;
            if (dir.empty()) {
              VFSD_CHECK(spec.output.has_value(), opt->file, ": no output folder: pass -o DIR or set \"output\"");
              dir = *spec.output;
            }
            const int threads = opt->threads;
            const MethodFactory make_method = [threads](const std::string& name) {
              MethodOptions mo;
              mo.threads = threads;
              return make_deformer(name, mo);
            };
            // What a full sweep records here (optional scenarios and methods that are missing are not due).
            const int total = available_cell_count(spec, make_method);
            if (!opt->merge.empty()) {
              VFSD_CHECK(!opt->report_only, "--merge and --report-only: pick one (--merge writes the reports too)");
              VFSD_CHECK(shard.count == 1, "--merge and --shard: pick one (--merge gathers every shard's records)");
              std::vector<std::filesystem::path> sources(opt->merge.begin(), opt->merge.end());
              const MergeResult m = merge_shards(spec, dir, sources);
              std::cout << "merged " << sources.size() << " folders into " << dir.string() << ": " << m.copied
                        << " records copied, " << m.kept << " already there, " << m.duplicates << " duplicates ignored; "
                        << m.finished << " of " << total << " cells finished\n";
              for (const auto& p : write_reports(spec, dir, total)) std::cout << "wrote " << p.string() << "\n";
              return static_cast<int>(kOk);
            }
            if (opt->report_only) {
              VFSD_CHECK(std::filesystem::is_directory(dir), "-o '", dir.string(), "': no such folder");
              check_scenarios(spec);  // scripts/slurm/submit.sh checks an experiment this way before queueing it
              if (const int unchecked = require_current_records(spec, dir); unchecked > 0)
                std::cerr << "vfsd experiment: warning: " << unchecked << " records in " << dir.string()
                          << " predate record inputs; they are reported unchecked\n";
              for (const auto& p : write_reports(spec, dir, total)) std::cout << "wrote " << p.string() << "\n";
              return static_cast<int>(kOk);
            }
            const std::string build = compiled_build_type();
            if (build == "Debug" && !opt->allow_debug)
              VFSD_THROW(InvalidInput, "this is a Debug build: its timings are meaningless; rebuild with "
                                       "-DCMAKE_BUILD_TYPE=Release (scripts/build.sh) or pass --allow-debug");
            if (build != "Release" && build != "RelWithDebInfo")
              std::cerr << "vfsd experiment: WARNING: build type '" << (build.empty() ? "(none)" : build)
                        << "': timings are not from a Release build\n";

            install_stop_handlers();
            RunnerSettings rs;
            rs.output_dir = dir;
            rs.resume = opt->resume;
            rs.shard = shard;
            rs.make_method = make_method;
            rs.cancelled = [] { return stop_signal() != 0; };
            rs.log = opt->quiet ? nullptr : &std::cerr;
            rs.tty_progress = progress_on_terminal();
            rs.build_type = build;
            const RunResult r = run_experiment(spec, rs);
            // Unavailable cells (optional method or file missing) are not expected in the summary.
            for (const auto& p : write_reports(spec, dir, total))
              if (!opt->quiet) std::cerr << "wrote " << p.string() << "\n";
            if (!opt->quiet)
              std::cerr << "vfsd experiment: " << spec.name << ": " << r.ran << " cells run (" << r.failed
                        << " failed), " << r.resumed << " resumed, " << r.unavailable << " unavailable, of "
                        << r.total + r.unavailable << " in shard " << shard.index << "/" << shard.count << " in "
                        << r.elapsed_s << " s" << (r.interrupted ? "; INTERRUPTED (run again with --resume)" : "")
                        << "\n";
            // A signal after the last cell finished interrupted nothing: the sweep is complete (the runner
            // says so), and 130 would contradict the line above.
            if (r.interrupted) return stopped_exit_code();
            // Failed cells are recorded with their error; the exit code says so unless --allow-failures.
            if (r.failed > 0 && !opt->allow_failures) {
              std::cerr << "vfsd experiment: " << r.failed << " of " << r.ran
                        << " cells FAILED (their records hold the error; --allow-failures exits 0)\n";
              return static_cast<int>(kWorkFailed);
            }
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
