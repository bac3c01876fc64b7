#include "sweep/runner.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_path.h"
#include "core/progress.h"
#include "core/statistics.h"
#include "core/timer.h"
#include "mesh/builtin.h"
#include "sweep/deformation_report.h"
#include "metrics/metric_registry.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

#ifndef VFSD_BUILD_TYPE
#define VFSD_BUILD_TYPE ""
#endif

namespace vfsd::sweep {

using json = nlohmann::json;
namespace fs = std::filesystem;

const char* compiled_build_type() { return VFSD_BUILD_TYPE; }

namespace {

constexpr const char* kRecordFormat = "vfsd-experiment-cell/1";

void write_all(int fd, const std::string& text, const fs::path& path) {
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      VFSD_THROW(IoError, path.string(), ": write failed: ", std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
}

/// Appends one line to cells.csv, flushed to disk before returning.
void append_durably(const fs::path& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) VFSD_THROW(IoError, path.string(), ": cannot open for appending: ", std::strerror(errno));
  try {
    write_all(fd, line, path);
    if (::fsync(fd) != 0) VFSD_THROW(IoError, path.string(), ": fsync failed: ", std::strerror(errno));
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

json stats(const std::vector<double>& v) {
  const auto med = median(v);
  if (!med) return nullptr;
  return {{"median", *med},
          {"min", *std::min_element(v.begin(), v.end())},
          {"max", *std::max_element(v.begin(), v.end())},
          {"all", v}};
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

std::string csv_value(const json* v) {
  if (!v || v->is_null()) return "";
  if (v->is_string()) return csv_escape(v->get<std::string>());
  if (v->is_boolean()) return v->get<bool>() ? "true" : "false";
  if (v->is_number_integer()) return std::to_string(v->get<long long>());
  if (v->is_number()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", v->get<double>());
    return buf;
  }
  return csv_escape(v->dump());
}

/// CSV column → where its value lives in a record: the cell's identity, then every metric's columns
/// from the metric registry (in its order), then the integration statistics and the timings.
const std::vector<std::pair<std::string, std::string>>& column_sources() {
  static const std::vector<std::pair<std::string, std::string>> cols = [] {
    std::vector<std::pair<std::string, std::string>> c = {
        {"index", "cell.index"},   {"id", "cell.id"},           {"scenario", "cell.scenario"},
        {"method", "cell.method"}, {"backend", "report.backend"}, {"amount", "cell.amount"},
        {"status", "status"},      {"vertices", "report.vertices"}, {"faces", "report.faces"},
        {"boundary_points", "cell.boundary_points"}, {"support", "report.regions.support"},
    };
    for (const MetricColumn& m : metric_columns()) c.emplace_back(m.header, "report.metrics." + m.key);
    const std::vector<std::pair<std::string, std::string>> tail = {
        {"steps_mean", "report.integration.steps_mean"},
        {"band_violations", "report.integration.band_violations"},
        {"repetitions", "timing.repetitions"},
        {"setup_ms", "timing.setup_ms"},
        {"deform_ms_median", "timing.deform_ms.median"},
        {"deform_ms_min", "timing.deform_ms.min"},
        {"deform_ms_max", "timing.deform_ms.max"},
        {"normals_ms_median", "timing.normals_ms.median"},
        {"metrics_ms", "timing.metrics_ms"},
        {"vps_integration", "timing.vps_integration"},
        {"vps_integration_normals", "timing.vps_integration_normals"},
        {"error", "error"},
    };
    c.insert(c.end(), tail.begin(), tail.end());
    return c;
  }();
  return cols;
}

std::string csv_header() {
  std::string h;
  for (const auto& c : csv_columns()) h += (h.empty() ? "" : ",") + c;
  return h + "\n";
}

/// The sweep's progress: on a terminal (tty) one redrawn line with the cell count, the ETA and the
/// running cell (core/progress.h); otherwise one log line per finished cell, without an ETA, so
/// that CI logs and pipes get results, not progress.
class Progress {
 public:
  Progress(std::ostream* log, bool tty, int total, int already)
      : log_(log), tty_(tty && log != nullptr), total_(total), done_(already), already_(already),
        line_(ProgressSettings{log, tty_, 0.0, 0.0}) {
    line_.phase("cells", total_ - already_);
  }

  void skip(int n) {
    total_ -= n;
    line_.phase("cells", total_ - already_);
    line_.advance(done_ - already_);
  }

  void warn(const std::string& msg) {
    if (!log_) return;
    line_.clear();
    *log_ << "warning: " << msg << "\n";
    log_->flush();
  }

  void start_cell(const Cell&, const std::string& what) {
    if (tty_) {
      line_.status(detail::concat(what, " ..."));
      line_.draw();
    }
  }

  void finish_cell(const std::string& what, const std::string& status, double cell_s) {
    ++done_;
    if (!log_) return;
    if (tty_) {
      line_.status(detail::concat(what, " ", status));
      line_.advance(1);
      line_.draw();
    } else {
      *log_ << "[" << done_ << "/" << total_ << "] " << status << " " << what << " (" << format_duration(cell_s)
            << ")\n";
      log_->flush();
    }
  }

  void end() {
    if (tty_ && line_.done() > 0) {  // the last line stays on the terminal
      line_.draw();
      line_.keep();
    }
  }

  double elapsed_s() const { return clock_.elapsed_ms() / 1000; }

 private:
  std::ostream* log_;
  bool tty_;
  int total_, done_, already_;
  ProgressReporter line_;
  Stopwatch clock_;
};

struct Loaded {
  std::shared_ptr<Problem> problem;
  Scenario scenario;
  double problem_ms = 0.0;
  std::string error;          // non-empty: every cell of the scenario fails with it
  bool unavailable = false;   // optional and missing: cells skipped
};

Loaded load(const ScenarioEntry& entry) {
  Loaded l;
  if (!fs::exists(entry.file)) {
    if (entry.optional) {
      l.unavailable = true;
      l.error = entry.file.string() + ": optional scenario file not found; its cells are skipped";
      return l;
    }
  }
  try {
    Stopwatch sw;
    l.scenario = load_scenario(entry.file);
    if (entry.mesh) l.scenario.mesh = *entry.mesh;
    if (entry.tolerance) l.scenario.integration.tolerance = *entry.tolerance;
    if (entry.inner_weight) l.scenario.inner.weight = *entry.inner_weight;
    l.problem = build_problem(l.scenario);
    l.problem_ms = sw.elapsed_ms();
  } catch (const std::exception& e) {
    l.error = e.what();
  }
  return l;
}

/// FNV-1a 64 of a file's bytes, "fnv1a64:<16 hex>" (change detection, not security); nullopt when
/// the file cannot be read (an optional scenario missing here).
std::optional<std::string> file_hash(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint64_t h = 14695981039346656037ull;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
  }
  char out[32];
  std::snprintf(out, sizeof out, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return std::string(out);
}

/// What determines the results of an experiment's cells (runner.h, "inputs"): the scenario files are
/// hashed once, every cell's inputs are then these plus its method and amount.
class CellInputs {
 public:
  CellInputs(const ExperimentSpec& spec, json method_settings) : spec_(spec), method_settings_(std::move(method_settings)) {
    const fs::path base = spec.source.has_parent_path() ? spec.source.parent_path() : fs::path();
    for (const ScenarioEntry& e : spec.scenarios) {
      hashes_.push_back(file_hash(e.file));
      // The override as the experiment file writes it (relative to its folder), so that the same
      // experiment run from another working directory or checkout has the same inputs.
      json mesh = nullptr;
      if (e.mesh) {
        mesh = *e.mesh;
        const fs::path rel = is_builtin_spec(*e.mesh) ? fs::path() : fs::path(*e.mesh).lexically_relative(base);
        if (!base.empty() && !rel.empty()) mesh = rel.generic_string();
      }
      meshes_.push_back(mesh);
    }
  }

  json of(const Cell& c) const {
    const ScenarioEntry& e = spec_.scenarios[static_cast<std::size_t>(c.scenario)];
    const auto s = static_cast<std::size_t>(c.scenario);
    return {{"experiment", spec_.name},
            {"scenario", hashes_[s] ? json(*hashes_[s]) : json(nullptr)},
            {"mesh", meshes_[s]},
            {"tolerance", e.tolerance ? json(*e.tolerance) : json(nullptr)},
            {"inner_weight", e.inner_weight ? json(*e.inner_weight) : json(nullptr)},
            {"method", spec_.methods[static_cast<std::size_t>(c.method)].name},
            {"method_settings", method_settings_},
            {"amount", c.amount},
            {"metrics", spec_.metrics},
            {"space_map", spec_.space_map},
            {"repetitions", spec_.repetitions}};
  }

  /// Why `record` may not be reused for `c` ("" when its inputs are this run's).
  std::string mismatch(const json& record, const Cell& c) const {
    const json* have = record.is_object() && record.contains("inputs") ? &record["inputs"] : nullptr;
    if (!have || !have->is_object())
      return "recorded without \"inputs\" (by an older vfsd), so whether it is stale cannot be checked";
    const json want = of(c);
    for (const auto& [key, value] : want.items()) {
      // An optional scenario missing here: its records cannot be checked against the file.
      if (key == "scenario" && value.is_null()) continue;
      const json got = have->contains(key) ? (*have)[key] : json(nullptr);
      if (got == value) continue;
      if (key == "experiment")
        return detail::concat("recorded by experiment ", got.dump(), ", not by ", value.dump());
      if (key == "scenario") return "scenario file changed since it was recorded";
      return detail::concat(key, " changed since it was recorded (", got.dump(), " then, ", value.dump(), " now)");
    }
    return "";
  }

 private:
  const ExperimentSpec& spec_;
  json method_settings_;
  std::vector<std::optional<std::string>> hashes_;
  std::vector<json> meshes_;
};

/// The records whose inputs differ from this run's, as resume, merge and --report-only meet them: the first
/// one (path and why) and how many; refuse() throws the one-line refusal naming the first.
struct StaleRecords {
  std::optional<std::pair<fs::path, std::string>> first;
  std::size_t count = 0;
  void note(const fs::path& path, const std::string& why) {
    if (!why.empty() && count++ == 0) first.emplace(path, why);
  }
  void refuse() const {
    if (!first) return;
    VFSD_THROW(InvalidInput, first->first.string(), ": ", first->second, " (pass a fresh -o folder or delete the record",
               count > 1 ? detail::concat("; ", count - 1, " more records there differ too") : std::string(), ")");
  }
};

}  // namespace

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [c, src] : column_sources()) n.push_back(c);
    return n;
  }();
  return names;
}

const std::vector<std::string>& csv_timing_columns() {
  static const std::vector<std::string> names = {"setup_ms",          "deform_ms_median", "deform_ms_min",
                                                 "deform_ms_max",     "normals_ms_median", "metrics_ms",
                                                 "vps_integration",   "vps_integration_normals"};
  return names;
}

std::string csv_row(const json& record) {
  std::string row;
  bool first = true;
  for (const auto& [c, src] : column_sources()) {
    if (!first) row += ",";
    first = false;
    row += csv_value(json_at_path(record, src));
  }
  return row;
}

fs::path record_path(const fs::path& dir, const Cell& cell) { return dir / "cells" / (cell.id + ".json"); }

json read_complete_record(const fs::path& dir, const Cell& cell) {
  const fs::path p = record_path(dir, cell);
  std::ifstream in(p, std::ios::binary);
  if (!in) return nullptr;
  std::ostringstream os;
  os << in.rdbuf();
  json j = json::parse(os.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != kRecordFormat) return nullptr;
  if (!j.contains("complete") || !j["complete"].is_boolean() || !j["complete"].get<bool>()) return nullptr;
  const json* id = json_at_path(j, "cell.id");
  if (!id || !id->is_string() || id->get<std::string>() != cell.id) return nullptr;
  return j;
}

namespace {
/// cells.csv from the finished records, in cell order.
void write_csv(const fs::path& csv, const std::map<int, json>& finished) {
  std::string text = csv_header();
  for (const auto& [i, r] : finished) text += csv_row(r) + "\n";
  write_text_atomically(csv, text);
}
}  // namespace

void check_scenarios(const ExperimentSpec& spec) {
  for (const ScenarioEntry& e : spec.scenarios) {
    if (!fs::exists(e.file)) {
      if (e.optional) continue;  // its cells are skipped with a warning
      VFSD_THROW(InvalidInput, spec.source.string(), ": scenario '", e.label, "': file '", e.file.string(),
                 "' not found (mark the entry \"optional\": true to skip it when missing)");
    }
    Scenario s = load_scenario(e.file);  // names the file and the key
    if (e.mesh) s.mesh = *e.mesh;
    // An optional entry whose mesh file is missing (datasets/ partly generated): its cells fail with the
    // loader's message, as before, instead of refusing the whole sweep.
    if (e.optional && !is_builtin_spec(s.mesh) && !fs::exists(s.mesh)) continue;
    const std::string mesh_key = e.mesh ? detail::concat(spec.source.string(), ": scenario '", e.label, "': key 'mesh'")
                                        : e.file.string() + ": key 'mesh'";
    try {
      // The spec only: building the mesh here would build every mesh (up to 1M vertices) twice.
      if (is_builtin_spec(s.mesh)) check_builtin_spec(s.mesh);
      else VFSD_CHECK(fs::is_regular_file(s.mesh), "mesh file '", s.mesh, "' not found");
    } catch (const InvalidInput& err) {
      VFSD_THROW(InvalidInput, mesh_key, ": ", err.what());
    }
    try {  // what build_problem checks without the mesh
      VFSD_CHECK(!s.central_auto, "key 'boundaries.central': 'auto' is placed by plane slicing, which only vfsd "
                                  "deform does (--central auto); give the polygon here");
      scenario_motion(s);
    } catch (const InvalidInput& err) {
      const std::string what = err.what();
      if (what.rfind(e.file.string() + ": ", 0) == 0) throw;
      VFSD_THROW(InvalidInput, e.file.string(), ": ", what);
    }
  }
}

int available_cell_count(const ExperimentSpec& spec, const MethodFactory& make_method) {
  std::vector<char> method_ok(spec.methods.size(), 1);
  for (std::size_t m = 0; m < spec.methods.size(); ++m) {
    if (!spec.methods[m].optional) continue;
    try {
      make_method(spec.methods[m].name);
    } catch (const InvalidInput&) {
      method_ok[m] = 0;
    } catch (const BackendUnavailable&) {
      method_ok[m] = 0;
    } catch (const std::exception&) {
      // Any other failure fails the method's cells: they are recorded, so they are expected.
    }
  }
  int n = 0;
  for (const Cell& c : enumerate_cells(spec)) {
    const ScenarioEntry& e = spec.scenarios[static_cast<std::size_t>(c.scenario)];
    if (e.optional && !fs::exists(e.file)) continue;
    n += method_ok[static_cast<std::size_t>(c.method)];
  }
  return n;
}

int require_current_records(const ExperimentSpec& spec, const fs::path& dir, const json& method_settings) {
  const CellInputs inputs(spec, method_settings);
  StaleRecords stale;
  int unchecked = 0;
  for (const Cell& c : enumerate_cells(spec)) {
    const json r = read_complete_record(dir, c);
    if (r.is_null()) continue;
    if (!r.contains("inputs")) {  // written before records held their inputs: reported, as before
      ++unchecked;
      continue;
    }
    stale.note(record_path(dir, c), inputs.mismatch(r, c));
  }
  stale.refuse();
  return unchecked;
}

MergeResult merge_shards(const ExperimentSpec& spec, const fs::path& dir, const std::vector<fs::path>& sources,
                         const json& method_settings) {
  for (const fs::path& src : sources)
    VFSD_CHECK(fs::is_directory(src / "cells"), "--merge '", src.string(), "': not an experiment output folder (no cells/)");
  const CellInputs inputs(spec, method_settings);
  const std::vector<Cell> cells = enumerate_cells(spec);
  std::error_code ec;
  // Every record is checked before anything is copied: a stale or foreign one refuses the merge.
  std::vector<fs::path> folders = {dir};
  for (const fs::path& src : sources)
    if (!fs::equivalent(src, dir, ec)) folders.push_back(src);
  std::vector<std::map<int, json>> found(folders.size());
  StaleRecords stale;
  for (std::size_t f = 0; f < folders.size(); ++f)
    for (const Cell& c : cells) {
      json r = read_complete_record(folders[f], c);
      if (r.is_null()) continue;
      stale.note(record_path(folders[f], c), inputs.mismatch(r, c));
      found[f].emplace(c.index, std::move(r));
    }
  stale.refuse();
  fs::create_directories(dir / "cells", ec);
  if (ec) VFSD_THROW(IoError, (dir / "cells").string(), ": cannot create folder: ", ec.message());
  MergeResult out;
  std::map<int, json> finished;
  for (const Cell& c : cells) {
    json have = found[0].count(c.index) ? found[0][c.index] : json(nullptr);
    if (!have.is_null()) ++out.kept;
    for (std::size_t f = 1; f < folders.size(); ++f) {
      const auto r = found[f].find(c.index);
      if (r == found[f].end()) continue;
      if (have.is_null()) {
        write_text_atomically(record_path(dir, c), r->second.dump(1) + "\n");
        have = r->second;
        ++out.copied;
      } else {
        ++out.duplicates;  // the same cell ran twice (overlapping shards): the first record stays
      }
    }
    if (!have.is_null()) finished.emplace(c.index, std::move(have));
  }
  write_csv(dir / "cells.csv", finished);
  out.finished = static_cast<int>(finished.size());
  return out;
}

namespace {

/// One run of run_experiment(), in named steps: open the folder, then scenario by scenario (problem
/// built once), method by method (prepare() once), cell by cell (timed repetitions, report, record).
class Sweep {
 public:
  Sweep(const ExperimentSpec& spec, const RunnerSettings& settings)
      : spec_(spec), settings_(settings), inputs_(spec, settings.method_settings) {}

  RunResult run() {
    open_folder();
    std::size_t i = 0;
    while (i < cells_.size() && !result_.interrupted) {
      std::size_t end = i;
      std::vector<const Cell*> pending;
      while (end < cells_.size() && cells_[end].scenario == cells_[i].scenario) {
        if (!finished_.count(cells_[end].index)) pending.push_back(&cells_[end]);
        ++end;
      }
      const ScenarioEntry& entry = spec_.scenarios[static_cast<std::size_t>(cells_[i].scenario)];
      i = end;
      if (pending.empty()) continue;
      // A missing optional scenario is skipped before the stop check: a signal after the last cell that
      // ran must not count its cells as interrupted work (exit 130 for a complete sweep).
      if (entry.optional && !fs::exists(entry.file)) {
        run_scenario(entry, pending);  // warns and skips
        continue;
      }
      if (cancelled()) {
        result_.interrupted = true;
        break;
      }
      run_scenario(entry, pending);
    }
    if (!result_.interrupted && cancelled()) result_.interrupted = result_.ran + result_.resumed < result_.total;
    progress_->end();
    result_.elapsed_s = progress_->elapsed_s();
    return result_;
  }

 private:
  bool cancelled() const { return settings_.cancelled && settings_.cancelled(); }

  MetricOptions metric_options() const {
    MetricOptions o;
    o.vfsd_space_map = spec_.space_map;
    return o;
  }

  /// Checks, creates and cleans DIR, reads the finished records and rebuilds cells.csv from them.
  void open_folder() {
    VFSD_CHECK(settings_.make_method, "run_experiment: no method factory");
    check_scenarios(spec_);
    dir_ = settings_.output_dir;
    VFSD_CHECK(!dir_.empty(), "run_experiment: no output folder (pass -o DIR or set \"output\" in ",
               spec_.source.string(), ")");
    std::error_code ec;
    fs::create_directories(dir_ / "cells", ec);
    if (ec) VFSD_THROW(IoError, (dir_ / "cells").string(), ": cannot create folder: ", ec.message());
    // Temporary files of an earlier run that was killed hard (SIGKILL, power loss) are never results.
    for (const fs::path& folder : {dir_, dir_ / "cells"})
      for (const auto& e : fs::directory_iterator(folder, ec))
        if (e.is_regular_file() && e.path().filename().string().find(".tmp.") != std::string::npos)
          fs::remove(e.path(), ec);
    const std::vector<Cell> all = enumerate_cells(spec_);
    cells_ = shard_cells(all, settings_.shard);
    csv_ = dir_ / "cells.csv";
    // Which cells are finished: every cell of the full enumeration (shards may share DIR). A record
    // whose inputs differ from this run's (stale, or another experiment's) refuses the whole run
    // before anything is written: reusing it would mix results, deleting it would lose one.
    StaleRecords stale;
    for (const auto& c : all) {
      json r = read_complete_record(dir_, c);
      if (r.is_null()) continue;
      stale.note(record_path(dir_, c), inputs_.mismatch(r, c));
      finished_.emplace(c.index, std::move(r));
    }
    if (!settings_.resume && !finished_.empty())
      VFSD_THROW(InvalidInput, dir_.string(), ": already holds ", finished_.size(), " finished cell records",
                 stale.count == 0
                     ? std::string(" of this experiment; pass --resume to continue the sweep or choose another folder")
                     : detail::concat(", ", stale.count, " of them not of this experiment's inputs (",
                                      stale.first->first.string(), ": ", stale.first->second, "); choose another folder"));
    stale.refuse();
    // cells.csv is rebuilt from the records: rows of cells that finished, in cell order, so a row
    // whose cell was interrupted between its record and its row is neither lost nor duplicated.
    write_csv(csv_, finished_);
    result_.total = static_cast<int>(cells_.size());
    for (const auto& c : cells_) result_.resumed += finished_.count(c.index) ? 1 : 0;
    progress_ = std::make_unique<Progress>(settings_.log, settings_.tty_progress, result_.total, result_.resumed);
  }

  void skip(int n) {
    result_.unavailable += n;
    result_.total -= n;
    progress_->skip(n);
  }

  /// The scenario's problem is built once for all its methods and amounts.
  void run_scenario(const ScenarioEntry& entry, const std::vector<const Cell*>& pending) {
    if (settings_.log && !settings_.tty_progress) {
      *settings_.log << "scenario " << entry.label << " (" << entry.file.string() << ")\n";
      settings_.log->flush();
    }
    const Loaded loaded = load(entry);
    if (loaded.unavailable) {
      progress_->warn(loaded.error);
      skip(static_cast<int>(pending.size()));
      return;
    }
    std::size_t k = 0;
    while (k < pending.size() && !result_.interrupted) {
      std::size_t kend = k;
      while (kend < pending.size() && pending[kend]->method == pending[k]->method) ++kend;
      run_method(entry, loaded, std::vector<const Cell*>(pending.begin() + static_cast<std::ptrdiff_t>(k),
                                                         pending.begin() + static_cast<std::ptrdiff_t>(kend)));
      k = kend;
    }
  }

  /// The method's deformer, built and prepared once for all its amounts. An optional method the
  /// factory refuses (InvalidInput, BackendUnavailable) skips its cells; any other failure fails them.
  void run_method(const ScenarioEntry& entry, const Loaded& loaded, const std::vector<const Cell*>& cells) {
    const MethodEntry& method = spec_.methods[static_cast<std::size_t>(cells.front()->method)];
    std::unique_ptr<Deformer> deformer;
    std::string error = loaded.error;
    double setup_ms = std::nan("");
    const auto unavailable = [&](const std::exception& e) {
      progress_->warn(detail::concat("method '", method.name, "' unavailable (", e.what(), "); its cells are skipped"));
      skip(static_cast<int>(cells.size()));
    };
    if (error.empty()) {
      try {
        deformer = settings_.make_method(method.name);
      } catch (const InvalidInput& e) {
        if (!method.optional) throw;
        return unavailable(e);
      } catch (const BackendUnavailable& e) {
        if (method.optional) return unavailable(e);
        error = e.what();
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    if (error.empty()) {
      try {
        Stopwatch sw;
        deformer->prepare(loaded.problem);
        setup_ms = sw.elapsed_ms();
      } catch (const std::exception& e) {
        error = std::string("prepare: ") + e.what();
      }
    }
    for (const Cell* cell : cells) {
      if (cancelled() || result_.interrupted) {
        result_.interrupted = true;
        return;
      }
      run_cell(entry, loaded, method, deformer.get(), error, setup_ms, *cell);
    }
  }

  /// The record's identity part.
  json cell_record(const ScenarioEntry& entry, const Loaded& loaded, const MethodEntry& method, const Cell& cell) {
    json record;
    record["format"] = kRecordFormat;
    record["experiment"] = spec_.name;
    record["build_type"] = settings_.build_type;
    record["inputs"] = inputs_.of(cell);
    record["cell"] = {{"index", cell.index},         {"id", cell.id},
                      {"scenario", entry.label},      {"scenario_file", entry.file.string()},
                      {"method", method.name},        {"amount_index", cell.amount_index},
                      {"amount", cell.amount}};
    if (loaded.problem) {
      record["cell"]["boundary_points"] = loaded.scenario.inner.points.size();
      record["cell"]["boundary_points_outer"] = loaded.scenario.outer.points.size();
      record["cell"]["mesh"] = loaded.scenario.mesh;
    }
    if (!entry.paper.empty()) record["cell"]["paper"] = entry.paper;
    return record;
  }

  /// The timed repetitions, the report and the policy of one cell into `record`; "" or the error.
  /// Sets `discard` when interrupted between repetitions (nothing of the cell is then written).
  std::string measure_cell(const Loaded& loaded, const MethodEntry& method, Deformer& deformer, double setup_ms,
                           const Cell& cell, json& record, bool& discard) {
    std::vector<double> deform_ms, normals_ms, wall_ms;
    DeformResult last;
    for (int rep = 0; rep < spec_.repetitions; ++rep) {
      if (rep > 0 && cancelled()) {
        discard = true;
        return "";
      }
      Stopwatch sw;
      last = deformer.deform(cell.amount);
      wall_ms.push_back(sw.elapsed_ms());
      deform_ms.push_back(last.deform_ms);
      normals_ms.push_back(last.normals_ms);
    }
    if (cancelled()) {
      discard = true;
      return "";
    }
    require_finite_result(last, method.name);  // before the metrics, which refuse non-finite positions
    Stopwatch msw;
    // A refining method's results index its refined problem (Deformer::result_problem()).
    const Problem& problem = deformer.result_problem() ? *deformer.result_problem() : *loaded.problem;
    record["report"] = settings_.make_report
                           ? settings_.make_report(problem, deformer, cell.amount, last, spec_.metrics)
                           : measured_report(problem, deformer, cell.amount, last, spec_.metrics, metric_options(),
                                             [&deformer](double a) { return deformer.deform(a).positions; });
    const double metrics_ms = msw.elapsed_ms();
    const double V = static_cast<double>(problem.rest.num_vertices());
    const double dmed = median(deform_ms).value_or(0.0), nmed = median(normals_ms).value_or(0.0);
    record["timing"] = {{"repetitions", spec_.repetitions},
                        {"problem_ms", loaded.problem_ms},
                        {"setup_ms", setup_ms},
                        {"deform_ms", stats(deform_ms)},
                        {"normals_ms", stats(normals_ms)},
                        {"wall_ms", stats(wall_ms)},
                        {"metrics_ms", metrics_ms},
                        {"vps_integration", dmed > 0 ? json(V * 1000.0 / dmed) : json(nullptr)},
                        {"vps_integration_normals",
                         dmed + nmed > 0 ? json(V * 1000.0 / (dmed + nmed)) : json(nullptr)}};
    // The one policy (deformation_report.h), as in vfsd deform: band violations fail the cell.
    std::string error = result_failure(last, method.name);
    if (error.empty() && settings_.on_result) settings_.on_result(cell, problem, method.name, last, *loaded.problem);
    return error;
  }

  void run_cell(const ScenarioEntry& entry, const Loaded& loaded, const MethodEntry& method, Deformer* deformer,
                const std::string& method_error, double setup_ms, const Cell& cell) {
    const std::string what = detail::concat(entry.label, " ", method.name, " λ=", cell.amount);
    progress_->start_cell(cell, what);
    Stopwatch cell_clock;
    json record = cell_record(entry, loaded, method, cell);
    std::string error = method_error;
    bool discard = false;
    if (error.empty()) {
      try {
        error = measure_cell(loaded, method, *deformer, setup_ms, cell, record, discard);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    if (discard) {  // interrupted mid-cell: nothing of it is written
      result_.interrupted = true;
      return;
    }
    record["status"] = error.empty() ? "ok" : "failed";
    record["error"] = error.empty() ? json(nullptr) : json(error);
    if (!error.empty() && !record.contains("timing")) record["timing"] = {{"setup_ms", setup_ms}};
    record["complete"] = true;
    write_text_atomically(record_path(dir_, cell), record.dump(1) + "\n");
    append_durably(csv_, csv_row(record) + "\n");
    ++result_.ran;
    if (!error.empty()) ++result_.failed;
    progress_->finish_cell(what, error.empty() ? "ok" : "FAILED: " + error, cell_clock.elapsed_ms() / 1000);
  }

  const ExperimentSpec& spec_;
  const RunnerSettings& settings_;
  const CellInputs inputs_;
  fs::path dir_, csv_;
  std::vector<Cell> cells_;
  std::map<int, json> finished_;
  RunResult result_;
  std::unique_ptr<Progress> progress_;
};

}  // namespace

RunResult run_experiment(const ExperimentSpec& spec, const RunnerSettings& settings) {
  return Sweep(spec, settings).run();
}

}  // namespace vfsd::sweep
