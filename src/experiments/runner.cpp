#include "experiments/runner.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_path.h"
#include "core/statistics.h"
#include "core/timer.h"
#include "experiments/deformation_report.h"
#include "metrics/metric_registry.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

#ifndef VFSD_BUILD_TYPE
#define VFSD_BUILD_TYPE ""
#endif

namespace vfsd::experiments {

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

void fsync_folder(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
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

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const long t = std::lround(s);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%.1fs", s);
  return buf;
}

const json* at_path(const json& j, const std::string& dotted) { return json_at_path(j, dotted); }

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

class Progress {
 public:
  Progress(std::ostream* log, bool tty, int total, int already)
      : log_(log), tty_(tty), total_(total), done_(already), already_(already) {}

  void skip(int n) { total_ -= n; }

  void warn(const std::string& msg) {
    if (!log_) return;
    clear_line();
    *log_ << "warning: " << msg << "\n";
    log_->flush();
  }

  void start_cell(const Cell& c, const std::string& what) {
    if (log_ && tty_) {
      line(detail::concat(what, " ..."));
    }
    (void)c;
  }

  void finish_cell(const std::string& what, const std::string& status, double cell_s) {
    ++done_;
    if (!log_) return;
    if (tty_) {
      line(detail::concat(what, " ", status));
    } else {
      *log_ << "[" << done_ << "/" << total_ << "] " << status << " " << what << " (" << format_duration(cell_s)
            << "; elapsed " << format_duration(clock_.elapsed_ms() / 1000) << ", ETA " << eta() << ")\n";
      log_->flush();
    }
  }

  void end() {
    if (log_ && tty_ && shown_) {
      *log_ << "\n";
      log_->flush();
      shown_ = false;
    }
  }

  double elapsed_s() const { return clock_.elapsed_ms() / 1000; }

 private:
  std::string eta() const {
    const int ran = done_ - already_;
    if (ran <= 0) return "?";
    return format_duration(elapsed_s() / ran * (total_ - done_));
  }
  void clear_line() {
    if (tty_ && shown_) {
      *log_ << "\r\033[K";
      shown_ = false;
    }
  }
  void line(const std::string& what) {
    const int pct = total_ ? 100 * done_ / total_ : 100;
    *log_ << "\r\033[K[" << done_ << "/" << total_ << " " << pct << "%] elapsed "
          << format_duration(elapsed_s()) << ", ETA " << eta() << "  " << what;
    log_->flush();
    shown_ = true;
  }

  std::ostream* log_;
  bool tty_;
  int total_, done_, already_;
  bool shown_ = false;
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
    l.problem = build_problem(l.scenario);
    l.problem_ms = sw.elapsed_ms();
  } catch (const std::exception& e) {
    l.error = e.what();
  }
  return l;
}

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
    row += csv_value(at_path(record, src));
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
  const json* id = at_path(j, "cell.id");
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

MergeResult merge_shards(const ExperimentSpec& spec, const fs::path& dir, const std::vector<fs::path>& sources) {
  std::error_code ec;
  fs::create_directories(dir / "cells", ec);
  if (ec) VFSD_THROW(IoError, (dir / "cells").string(), ": cannot create folder: ", ec.message());
  for (const fs::path& src : sources)
    VFSD_CHECK(fs::is_directory(src / "cells"), "--merge '", src.string(), "': not an experiment output folder (no cells/)");
  MergeResult out;
  std::map<int, json> finished;
  for (const Cell& c : enumerate_cells(spec)) {
    json have = read_complete_record(dir, c);
    if (!have.is_null()) ++out.kept;
    for (const fs::path& src : sources) {
      if (fs::equivalent(src, dir, ec)) continue;
      json r = read_complete_record(src, c);
      if (r.is_null()) continue;
      if (have.is_null()) {
        write_text_atomically(record_path(dir, c), r.dump(1) + "\n");
        have = std::move(r);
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

RunResult run_experiment(const ExperimentSpec& spec, const RunnerSettings& settings) {
  VFSD_CHECK(settings.make_method, "run_experiment: no method factory");
  for (const auto& e : spec.scenarios)
    if (!e.optional && !fs::exists(e.file))
      VFSD_THROW(InvalidInput, spec.source.string(), ": scenario '", e.label, "': file '", e.file.string(),
                 "' not found (mark the entry \"optional\": true to skip it when missing)");
  const fs::path dir = settings.output_dir;
  VFSD_CHECK(!dir.empty(), "run_experiment: no output folder (pass -o DIR or set \"output\" in ", spec.source.string(), ")");
  std::error_code ec;
  fs::create_directories(dir / "cells", ec);
  if (ec) VFSD_THROW(IoError, (dir / "cells").string(), ": cannot create folder: ", ec.message());

  // Temporary files of an earlier run that was killed hard (SIGKILL, power loss) are never results.
  for (const fs::path& folder : {dir, dir / "cells"})
    for (const auto& e : fs::directory_iterator(folder, ec))
      if (e.is_regular_file() && e.path().filename().string().find(".tmp.") != std::string::npos)
        fs::remove(e.path(), ec);

  const std::vector<Cell> all = enumerate_cells(spec);
  const std::vector<Cell> cells = shard_cells(all, settings.shard);
  const fs::path csv = dir / "cells.csv";

  // Which cells are finished: every cell of the full enumeration (shards may share DIR).
  std::map<int, json> finished;
  for (const auto& c : all) {
    json r = read_complete_record(dir, c);
    if (!r.is_null()) finished.emplace(c.index, std::move(r));
  }
  if (!settings.resume && !finished.empty())
    VFSD_THROW(InvalidInput, dir.string(), ": already holds ", finished.size(),
               " finished cell records of this experiment; pass --resume to continue the sweep or choose another folder");
  // cells.csv is rebuilt from the records: rows of cells that finished, in cell order, so a row
  // whose cell was interrupted between its record and its row is neither lost nor duplicated.
  write_csv(csv, finished);

  RunResult result;
  result.total = static_cast<int>(cells.size());
  for (const auto& c : cells) result.resumed += finished.count(c.index) ? 1 : 0;
  Progress progress(settings.log, settings.tty_progress, result.total, result.resumed);
  const auto cancelled = [&] { return settings.cancelled && settings.cancelled(); };

  std::size_t i = 0;
  while (i < cells.size() && !result.interrupted) {
    // One scenario at a time: its problem is built once for all its methods and amounts.
    std::size_t end = i;
    std::vector<const Cell*> pending;
    while (end < cells.size() && cells[end].scenario == cells[i].scenario) {
      if (!finished.count(cells[end].index)) pending.push_back(&cells[end]);
      ++end;
    }
    const ScenarioEntry& entry = spec.scenarios[static_cast<std::size_t>(cells[i].scenario)];
    i = end;
    if (pending.empty()) continue;
    if (cancelled()) {
      result.interrupted = true;
      break;
    }
    if (settings.log && !settings.tty_progress) {
      *settings.log << "scenario " << entry.label << " (" << entry.file.string() << ")\n";
      settings.log->flush();
    }
    const Loaded loaded = load(entry);
    if (loaded.unavailable) {
      progress.warn(loaded.error);
      result.unavailable += static_cast<int>(pending.size());
      result.total -= static_cast<int>(pending.size());
      progress.skip(static_cast<int>(pending.size()));
      continue;
    }

    std::size_t k = 0;
    while (k < pending.size() && !result.interrupted) {
      // One method at a time: prepare() once for all its amounts.
      std::size_t kend = k;
      while (kend < pending.size() && pending[kend]->method == pending[k]->method) ++kend;
      const MethodEntry& method = spec.methods[static_cast<std::size_t>(pending[k]->method)];
      std::unique_ptr<Deformer> deformer;
      std::string method_error = loaded.error;
      double setup_ms = std::nan("");
      bool skip_method = false;
      if (method_error.empty()) {
        try {
          deformer = settings.make_method(method.name);
        } catch (const InvalidInput& e) {
          if (!method.optional) throw;
          skip_method = true;
          progress.warn(detail::concat("method '", method.name, "' unavailable (", e.what(), "); its cells are skipped"));
        } catch (const BackendUnavailable& e) {
          if (!method.optional) {
            method_error = e.what();
          } else {
            skip_method = true;
            progress.warn(detail::concat("method '", method.name, "' unavailable (", e.what(), "); its cells are skipped"));
          }
        } catch (const std::exception& e) {
          method_error = e.what();
        }
      }
      if (skip_method) {
        result.unavailable += static_cast<int>(kend - k);
        result.total -= static_cast<int>(kend - k);
        progress.skip(static_cast<int>(kend - k));
        k = kend;
        continue;
      }
      if (method_error.empty()) {
        try {
          Stopwatch sw;
          deformer->prepare(loaded.problem);
          setup_ms = sw.elapsed_ms();
        } catch (const std::exception& e) {
          method_error = std::string("prepare: ") + e.what();
        }
      }

      for (; k < kend; ++k) {
        const Cell& cell = *pending[k];
        if (cancelled()) {
          result.interrupted = true;
          break;
        }
        const std::string what = detail::concat(entry.label, " ", method.name, " λ=", cell.amount);
        progress.start_cell(cell, what);
        Stopwatch cell_clock;
        json record;
        record["format"] = kRecordFormat;
        record["experiment"] = spec.name;
        record["build_type"] = settings.build_type;
        record["cell"] = {{"index", cell.index},
                          {"id", cell.id},
                          {"scenario", entry.label},
                          {"scenario_file", entry.file.string()},
                          {"method", method.name},
                          {"amount_index", cell.amount_index},
                          {"amount", cell.amount}};
        if (loaded.problem) {
          record["cell"]["boundary_points"] = loaded.scenario.inner.points.size();
          record["cell"]["boundary_points_outer"] = loaded.scenario.outer.points.size();
          record["cell"]["mesh"] = loaded.scenario.mesh;
        }
        if (!entry.paper.empty()) record["cell"]["paper"] = entry.paper;
        std::string error = method_error;
        bool discard = false;
        if (error.empty()) {
          try {
            std::vector<double> deform_ms, normals_ms, wall_ms;
            DeformResult last;
            for (int rep = 0; rep < spec.repetitions; ++rep) {
              if (rep > 0 && cancelled()) {
                discard = true;
                break;
              }
              Stopwatch sw;
              last = deformer->deform(cell.amount);
              wall_ms.push_back(sw.elapsed_ms());
              deform_ms.push_back(last.deform_ms);
              normals_ms.push_back(last.normals_ms);
            }
            if (!discard && cancelled()) discard = true;
            if (!discard) {
              require_finite_result(last, method.name);
              Stopwatch msw;
              json report = settings.make_report
                                ? settings.make_report(*loaded.problem, *deformer, cell.amount, last, spec.metrics)
                                : measured_report(*loaded.problem, *deformer, cell.amount, last, spec.metrics);
              const double metrics_ms = msw.elapsed_ms();
              const double V = static_cast<double>(loaded.problem->rest.num_vertices());
              const double dmed = median(deform_ms).value_or(0.0), nmed = median(normals_ms).value_or(0.0);
              record["report"] = std::move(report);
              record["timing"] = {{"repetitions", spec.repetitions},
                                  {"problem_ms", loaded.problem_ms},
                                  {"setup_ms", setup_ms},
                                  {"deform_ms", stats(deform_ms)},
                                  {"normals_ms", stats(normals_ms)},
                                  {"wall_ms", stats(wall_ms)},
                                  {"metrics_ms", metrics_ms},
                                  {"vps_integration", dmed > 0 ? json(V * 1000.0 / dmed) : json(nullptr)},
                                  {"vps_integration_normals",
                                   dmed + nmed > 0 ? json(V * 1000.0 / (dmed + nmed)) : json(nullptr)}};
              error = result_failure(last);  // the one policy (deformation_report.h), as in vfsd deform
              if (error.empty() && settings.on_result) settings.on_result(cell, *loaded.problem, method.name, last);
            }
          } catch (const std::exception& e) {
            error = e.what();
          }
        }
        if (discard) {  // interrupted mid-cell: nothing of it is written
          result.interrupted = true;
          break;
        }
        record["status"] = error.empty() ? "ok" : "failed";
        record["error"] = error.empty() ? json(nullptr) : json(error);
        if (!error.empty() && !record.contains("timing")) record["timing"] = {{"setup_ms", setup_ms}};
        record["complete"] = true;
        write_text_atomically(record_path(dir, cell), record.dump(1) + "\n");
        append_durably(csv, csv_row(record) + "\n");
        ++result.ran;
        if (!error.empty()) ++result.failed;
        progress.finish_cell(what, error.empty() ? "ok" : "FAILED: " + error, cell_clock.elapsed_ms() / 1000);
      }
      k = std::max(k, kend);
      if (result.interrupted) break;
    }
  }
  if (!result.interrupted && cancelled()) result.interrupted = result.ran + result.resumed < result.total;
  progress.end();
  result.elapsed_s = progress.elapsed_s();
  return result;
}

}  // namespace vfsd::experiments
