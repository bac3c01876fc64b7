#pragma once
/// \file runner.h
/// Runs the cells of an experiment and writes, as soon as each cell finishes, one JSON record
/// (DIR/cells/<cell-id>.json, written to a temporary file, fsync'ed and renamed) and one CSV row
/// (DIR/cells.csv, appended, flushed and fsync'ed). Interrupting (the `cancelled` callback turning
/// true) stops before the next cell or discards the running one: nothing partial is ever written.
/// `resume` skips cells whose record is complete and rebuilds cells.csv from the records, so a
/// resumed sweep ends with exactly the rows of an uninterrupted one.
///
/// Every record holds "inputs", the fingerprint of what determines the cell's result: {experiment
/// (its name), scenario (FNV-1a 64 hash of the scenario file's bytes, "fnv1a64:<16 hex>"), mesh,
/// tolerance, inner_weight (the entry's overrides or null; a mesh path relative to the experiment
/// file's folder), method, method_settings (RunnerSettings::method_settings), amount, metrics,
/// space_map, repetitions}. Resume and merge reuse a record only when its inputs equal this run's: one
/// that differs, or an older record without "inputs", refuses the whole run (InvalidInput naming the
/// record and what differs) before anything is written, so nothing is lost and no summary mixes
/// results of different inputs. Not fingerprinted: the content of a mesh file (its path is, through
/// the scenario or the override), threads and the build. A record of an optional scenario whose file
/// is missing here is compared without the scenario hash.
///
/// Methods come from the caller's factory (the `vfsd` tool passes the method registry's make_deformer,
/// tests pass fakes); reports and their metrics from deformation_report.h and the metric registry, so
/// the CSV columns are the registry's. A cell whose result fails the one policy (result_failure: a
/// non-finite position, support vertices inside a tube) is recorded as failed, with its report.

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "deform/deformer.h"
#include "sweep/cells.h"
#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

/// Builds the deformer of a method name. Throwing InvalidInput or BackendUnavailable for an entry
/// marked optional skips its cells (with a warning); any other failure fails its cells.
using MethodFactory = std::function<std::unique_ptr<Deformer>(const std::string& method)>;

/// Replaces measured_report() (deformation_report.h) for the report of one deformation, its "metrics"
/// block included, for the metric names of the experiment (tests use it to skip the metrics).
using ReportFn = std::function<nlohmann::json(const Problem& problem, const Deformer& deformer, double amount,
                                              const DeformResult& result, const std::vector<std::string>& metrics)>;

struct RunnerSettings {
  std::filesystem::path output_dir;      ///< DIR (created if missing)
  bool resume = false;                   ///< skip cells with a complete record; else DIR must hold none
  Shard shard;                           ///< default 0/1: all cells
  MethodFactory make_method;             ///< required
  ReportFn make_report;                  ///< empty (default): measured_report()
  /// Called with every result that passed the policy, before its record is written (e.g. `vfsd compare`
  /// writes the deformed mesh); throwing fails the cell with the message. May be empty. `problem` is the
  /// one the result indexes (a refining method's refined problem, Deformer::result_problem()), `prepared`
  /// the scenario's: a refined problem's first prepared.rest.num_vertices() vertices are the original ones.
  std::function<void(const Cell& cell, const Problem& problem, const std::string& method,
                     const DeformResult& result, const Problem& prepared)>
      on_result;
  std::function<bool()> cancelled;       ///< polled between cells and repetitions (may be empty)
  std::ostream* log = nullptr;           ///< progress and warnings (nullptr: silent)
  bool tty_progress = false;             ///< one '\r'-updated line instead of a line per cell
  std::string build_type;                ///< recorded in every record (e.g. "Release")
  /// The factory's settings that change results (e.g. `vfsd compare --steps`: {"steps": 8}); part of
  /// every record's "inputs", so a resume with other settings is refused. Default {} (none).
  nlohmann::json method_settings = nlohmann::json::object();
};

struct RunResult {
  int total = 0;          ///< cells in this shard
  int ran = 0;            ///< cells run and recorded now (ok or failed)
  int failed = 0;         ///< of those, failed
  int resumed = 0;        ///< cells skipped because their record was complete
  int unavailable = 0;    ///< cells skipped: optional scenario file missing or optional method unknown
  bool interrupted = false;
  double elapsed_s = 0.0;
};

/// Runs the shard's cells. \throw InvalidInput before any cell for what check_scenarios() refuses,
/// a DIR that already holds records without `resume`, a record whose "inputs" differ from this run's
/// (with or without `resume`); IoError when DIR cannot be written. A cell that fails (a problem its
/// mesh cannot be built into, solver failure, NaN) is recorded with its error and the sweep continues.
RunResult run_experiment(const ExperimentSpec& spec, const RunnerSettings& settings);

/// The up-front check of run_experiment (so `experiment`, `compare` and `regress` refuse a bad
/// scenario with exit 2 before running anything, instead of recording failed cells when the sweep
/// reaches it): every scenario file is loaded with its entry's overrides, its motion derived, its
/// mesh checked cheaply (a builtin: spec parsed, check_builtin_spec(), nothing built; a mesh file must
/// exist). An optional entry whose file is missing is skipped (its cells are, as before).
/// \throw InvalidInput naming the scenario file and key, or the experiment file, entry and 'mesh'.
void check_scenarios(const ExperimentSpec& spec);

/// The cells a full run records: every cell except those of an optional scenario whose file is
/// missing and of an optional method the factory refuses (InvalidInput, BackendUnavailable), which
/// the runner skips. What summary.md counts a sweep against ("Partial: k of n").
int available_cell_count(const ExperimentSpec& spec, const MethodFactory& make_method);

/// \throw InvalidInput naming the first complete record in DIR whose "inputs" differ from `spec`'s with
/// `method_settings` (stale, or another experiment's), as --resume refuses it: what `--report-only` checks
/// before it reports the records. Returns how many records hold no "inputs" (written by an older vfsd):
/// those cannot be checked, and are reported all the same (the caller warns).
int require_current_records(const ExperimentSpec& spec, const std::filesystem::path& dir,
                             const nlohmann::json& method_settings = nlohmann::json::object());

struct MergeResult {
  int copied = 0;      ///< records copied into DIR
  int kept = 0;        ///< records DIR already held
  int duplicates = 0;  ///< records of a cell found again in a later source (not copied)
  int finished = 0;    ///< complete records in DIR afterwards (rows of the rebuilt cells.csv)
};

/// Gathers the complete records of shard output folders (`--shard i/n` runs on other machines) into
/// DIR/cells and rebuilds DIR/cells.csv from all of DIR's records in cell order; then the reports
/// can be written as after one run. Incomplete records are ignored, a cell DIR already holds is
/// kept. \throw InvalidInput for a source without cells/, for a record (in DIR or a source) whose
/// "inputs" differ from `spec`'s with `method_settings` (then nothing is copied), IoError when DIR
/// cannot be written.
MergeResult merge_shards(const ExperimentSpec& spec, const std::filesystem::path& dir,
                         const std::vector<std::filesystem::path>& sources,
                         const nlohmann::json& method_settings = nlohmann::json::object());

/// Column names of cells.csv, in order.
const std::vector<std::string>& csv_columns();
/// The columns that hold timings (differ between runs; everything else is reproducible).
const std::vector<std::string>& csv_timing_columns();
/// One CSV row (no newline) for a record.
std::string csv_row(const nlohmann::json& record);

/// The path of a cell's record.
std::filesystem::path record_path(const std::filesystem::path& dir, const Cell& cell);
/// The record of `cell` if it exists, parses and is complete ("complete": true); otherwise null.
nlohmann::json read_complete_record(const std::filesystem::path& dir, const Cell& cell);

/// The compiled-in CMAKE_BUILD_TYPE of this library ("" when none was set).
const char* compiled_build_type();

}  // namespace vfsd::sweep
