#include "sweep/reports.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "core/atomic_file.h"
#include "core/json_path.h"
#include "core/process_environment.h"
#include "core/statistics.h"
#include "sweep/cells.h"
#include "sweep/runner.h"
#include "metrics/metric_registry.h"

namespace vfsd::sweep {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// The number at a dotted key of a record (core/json_path.h), NaN when absent or not a number.
double num(const json& j, const std::string& dotted_key) {
  const json* v = json_at_path(j, dotted_key);
  return v && v->is_number() ? v->get<double>() : std::nan("");
}

std::string fmt(double v, const char* f = "%.3g") {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// 1234567 → "1,234,567" (the paper's style).
std::string thousands(double v) {
  if (!std::isfinite(v)) return "–";
  const std::string digits = std::to_string(std::llround(v));
  std::string out;
  const std::size_t lead = digits[0] == '-' ? 1 : 0;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > lead && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

/// The median of the finite values (core/statistics.h), NaN (printed "–") when there are none.
double median_or_nan(const std::vector<double>& v) { return median(v).value_or(std::nan("")); }

std::string label_of(const json& r) { return r["cell"]["scenario"].get<std::string>(); }
std::string method_of(const json& r) { return r["cell"]["method"].get<std::string>(); }
bool ok(const json& r) { return r.value("status", "") == "ok"; }

}  // namespace

std::vector<json> load_records(const ExperimentSpec& spec, const fs::path& dir) {
  std::vector<json> out;
  for (const auto& c : enumerate_cells(spec)) {
    json r = read_complete_record(dir, c);
    if (!r.is_null()) out.push_back(std::move(r));
  }
  return out;
}

std::string describe_machine() {
  std::string model;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 1);
      while (!model.empty() && model.front() == ' ') model.erase(model.begin());
      break;
    }
  if (model.empty()) model = "unknown CPU";
  std::ostringstream os;
  os << model << ", " << std::thread::hardware_concurrency() << " logical cores, build type "
     << (*compiled_build_type() ? compiled_build_type() : "(none)") << ", malloc huge pages "
     << (huge_page_malloc_requested() ? "on" : "off");
  // OpenBLAS's spinning worker threads compete with the deformers for the cores (process_environment.h).
  const char* blas = std::getenv("OPENBLAS_NUM_THREADS");
  os << ", OPENBLAS_NUM_THREADS " << (blas != nullptr ? blas : "unset");
  return os.str();
}

double fit_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0) || !std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
  }
  if (n < 2) return std::nan("");
  // Over sizes within a factor kMinFitSpan of each other the slope is timing noise divided by a tiny log
  // spread (two 1M rows of different meshes gave p = 3812), so there is no exponent to report.
  double lo = INFINITY, hi = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i])) lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
  if (hi < kMinFitSpan * lo) return std::nan("");
  const double den = n * sxx - sx * sx;
  return den > 0 ? (n * sxy - sx * sy) / den : std::nan("");
}

std::string summary_markdown(const ExperimentSpec& spec, const std::vector<json>& records, int total_cells) {
  std::ostringstream os;
  os << "# " << spec.name << ": summary\n\n";
  if (!spec.description.empty()) os << spec.description << "\n\n";
  os << "Machine: " << describe_machine() << ". Amounts: ";
  for (std::size_t i = 0; i < spec.amounts.size(); ++i) os << (i ? ", " : "") << spec.amounts[i];
  os << "; " << spec.repetitions << " timed repetitions per cell.\n\n";
  if (static_cast<int>(records.size()) < total_cells)
    os << "**Partial:** " << records.size() << " of " << total_cells << " cells have finished records.\n\n";
  // The metric columns with a summary title (metric registry order): their worst value over the amounts.
  std::vector<MetricColumn> cols;
  for (const MetricColumn& c : metric_columns())
    if (!c.summary_title.empty()) cols.push_back(c);
  os << "Per scenario × method, over its amounts: the worst value of each metric column below, the setup time "
        "and the median of the cells' median deform times.\n\n";
  os << "| scenario | method | cells ok / failed |";
  for (const auto& c : cols) os << " " << c.summary_title << " |";
  os << " setup ms | deform ms (median) |\n|---|---|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) os << "---|";
  os << "---|---|\n";
  const auto worse = [](double a, double b) { return std::isfinite(b) ? (std::isfinite(a) ? std::max(a, b) : b) : a; };
  for (const auto& sc : spec.scenarios)
    for (const auto& m : spec.methods) {
      int n_ok = 0, n_fail = 0;
      std::vector<double> worst(cols.size(), std::nan("")), setup, deform;
      std::string first_error;
      for (const auto& r : records) {
        if (label_of(r) != sc.label || method_of(r) != m.name) continue;
        if (!ok(r)) {
          ++n_fail;
          if (first_error.empty() && r["error"].is_string()) first_error = r["error"].get<std::string>();
          continue;
        }
        ++n_ok;
        for (std::size_t c = 0; c < cols.size(); ++c) {
          const double v = num(r, "report.metrics." + cols[c].key);
          worst[c] = worse(worst[c], cols[c].worst == MetricColumn::Worst::MaxAbs ? std::fabs(v) : v);
        }
        setup.push_back(num(r, "timing.setup_ms"));
        deform.push_back(num(r, "timing.deform_ms.median"));
      }
      if (n_ok + n_fail == 0) continue;
      os << "| " << sc.label << " | " << m.name << " | " << n_ok << " / " << n_fail << " |";
      for (std::size_t c = 0; c < cols.size(); ++c) os << " " << fmt(worst[c], cols[c].format) << " |";
      os << " " << fmt(median_or_nan(setup), "%.1f") << " | " << fmt(median_or_nan(deform), "%.1f") << " |\n";
      if (!first_error.empty()) {
        std::string e = first_error.substr(0, 200);
        std::replace(e.begin(), e.end(), '|', '/');
        std::replace(e.begin(), e.end(), '\n', ' ');
        os << "| | ↳ first error: " << e << " |";
        for (std::size_t c = 0; c < cols.size() + 3; ++c) os << " |";
        os << "\n";
      }
    }
  os << "\nPer-cell figures: `cells.csv` and `cells/*.json`.\n";
  return os.str();
}

namespace {
/// "3.1e-06 (20084 vertices)" (the vertices compared; all support vertices by default) when the record has the RK4 reference error (metric "reference_error"), else "–".
std::string reference_error_cell(const json& r) {
  const json* e = r.contains("report") && r["report"].contains("metrics") ? &r["report"]["metrics"] : nullptr;
  if (!e || !e->contains("reference_error") || !(*e)["reference_error"].is_object()) return "–";
  const json& ref = (*e)["reference_error"];
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2g (%d vertices)", ref.value("max_relative", NAN), ref.value("samples", 0));
  return buf;
}
}  // namespace

std::string table1_markdown(const ExperimentSpec& spec, const std::vector<json>& records) {
  std::ostringstream os;
  os << "# Table 1: vertices per second (von Funck, Theisel, Seidel)\n\n";
  os << "Ours: " << describe_machine() << "; median of " << spec.repetitions
     << " repetitions, range in brackets; all mesh vertices counted, as in the paper. "
        "Paper: 2.6 GHz Opteron CPU and a GeForce 6800GT (GLSL). Ratio = ours / paper (median). The last "
        "column is the largest distance of the support vertices (the count in brackets) from RK4 path lines "
        "with many fixed steps, relative to the bounding-box diagonal (the issue 8 target is 1e-5).\n\n";
  os << "| shape | vertices (ours / paper) | boundary points | method | amount | v/s integration | paper | ratio | "
        "v/s integration + normals | paper | ratio | max error vs RK4 / diag |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> skipped;
  for (const auto& sc : spec.scenarios)
    for (const auto& m : spec.methods) {
      bool any = false;
      for (const auto& r : records) {
        if (label_of(r) != sc.label || method_of(r) != m.name) continue;
        any = true;
        const double V = num(r, "report.vertices");
        auto paper = [&](const char* k) {
          const auto it = sc.paper.find(k);
          return it == sc.paper.end() ? std::string("–") : thousands(it->second);
        };
        auto ratio = [&](const char* k, double ours) {
          const auto it = sc.paper.find(k);
          if (it == sc.paper.end() || !(it->second > 0) || !std::isfinite(ours)) return std::string("–");
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.2g×", ours / it->second);
          return std::string(buf);
        };
        os << "| " << sc.label << " | " << thousands(V) << " / " << paper("vertices") << " | "
           << (r["cell"].contains("boundary_points") ? std::to_string(r["cell"]["boundary_points"].get<int>()) : "–")
           << " | " << m.name << " | " << r["cell"]["amount"].get<double>() << " | ";
        if (!ok(r)) {
          std::string e = r["error"].is_string() ? r["error"].get<std::string>().substr(0, 120) : "failed";
          std::replace(e.begin(), e.end(), '|', '/');
          os << "failed: " << e << " | " << paper("integration_vps") << " | | | " << paper("normals_vps") << " | | |\n";
          continue;
        }
        const double dmed = num(r, "timing.deform_ms.median");
        const double dmin = num(r, "timing.deform_ms.min"), dmax = num(r, "timing.deform_ms.max");
        const double nmed = num(r, "timing.normals_ms.median");
        const auto& all_d = r["timing"]["deform_ms"]["all"];
        const auto& all_n = r["timing"]["normals_ms"]["all"];
        double tmin = INFINITY, tmax = 0;
        for (std::size_t i = 0; i < all_d.size() && i < all_n.size(); ++i) {
          const double t = all_d[i].get<double>() + all_n[i].get<double>();
          tmin = std::min(tmin, t), tmax = std::max(tmax, t);
        }
        os << thousands(V * 1000 / dmed) << " [" << thousands(V * 1000 / dmax) << "–" << thousands(V * 1000 / dmin)
           << "] | " << paper("integration_vps") << " | " << ratio("integration_vps", V * 1000 / dmed) << " | "
           << thousands(V * 1000 / (dmed + nmed)) << " [" << thousands(V * 1000 / tmax) << "–"
           << thousands(V * 1000 / tmin) << "] | " << paper("normals_vps") << " | "
           << ratio("normals_vps", V * 1000 / (dmed + nmed)) << " | " << reference_error_cell(r) << " |\n";
      }
      if (!any) skipped.push_back(sc.label + " × " + m.name);
    }
  if (!skipped.empty()) {
    os << "\nNo record (method not in this build, scenario file missing, or not run yet): ";
    for (std::size_t i = 0; i < skipped.size(); ++i) os << (i ? "; " : "") << skipped[i];
    os << ".\n";
  }
  return os.str();
}

std::string scaling_markdown(const ExperimentSpec& spec, const std::vector<json>& records) {
  std::ostringstream os;
  os << "# Scaling: time versus vertex count\n\n";
  os << "Machine: " << describe_machine() << ". Times are medians of " << spec.repetitions
     << " repetitions (setup is timed once per scenario and method); frame: the deformation, + normals: "
        "the sum of the deformation's and the normals' medians; vertices/s: all vertices over the frame "
        "(VFSD integrates only the support's). Exponent p: least-squares fit of t ≈ c·V^p on log-log "
        "axes, per amount, over the distinct sizes.\n\n";
  for (const auto& m : spec.methods) {
    struct Point {
      double amount, vertices, setup, frame;
    };
    std::vector<Point> points;
    std::ostringstream rows;
    for (const auto& sc : spec.scenarios)
      for (const auto& r : records) {
        if (label_of(r) != sc.label || method_of(r) != m.name) continue;
        const double a = num(r, "cell.amount"), v = num(r, "report.vertices");
        rows << "| " << sc.label << " | " << fmt(a, "%g") << " | " << thousands(v) << " | ";
        if (!ok(r)) {
          rows << "| failed | | | |\n";
          continue;
        }
        const double s = num(r, "timing.setup_ms"), f = num(r, "timing.deform_ms.median");
        const double fmin = num(r, "timing.deform_ms.min"), fmax = num(r, "timing.deform_ms.max");
        points.push_back({a, v, s, f});
        rows << thousands(num(r, "report.regions.support")) << " | " << fmt(s, "%.1f") << " | " << fmt(f, "%.1f")
             << " [" << fmt(fmin, "%.1f") << "–" << fmt(fmax, "%.1f") << "] | "
             << fmt(f + num(r, "timing.normals_ms.median"), "%.1f") << " | " << thousands(v * 1000 / f) << " |\n";
      }
    if (rows.str().empty()) continue;
    os << "## " << m.name << "\n\n| scenario | amount | vertices | support | setup ms | frame ms (median [range]) | "
          "+ normals ms | vertices/s |\n|---|---|---|---|---|---|---|---|\n"
       << rows.str() << "\n";
    for (const double amount : spec.amounts) {
      // One point per size: the setup does not depend on the amount, and a size measured twice (two
      // scenarios of one vertex count) would weigh double.
      std::vector<double> V, setup, frame;
      for (const Point& p : points)
        if (p.amount == amount && std::find(V.begin(), V.end(), p.vertices) == V.end())
          V.push_back(p.vertices), setup.push_back(p.setup), frame.push_back(p.frame);
      if (V.empty()) continue;
      os << "Fitted exponent" << (spec.amounts.size() > 1 ? " at λ = " + fmt(amount, "%g") : std::string()) << ": ";
      const double p_setup = fit_exponent(V, setup), p_frame = fit_exponent(V, frame);
      const auto [lo, hi] = std::minmax_element(V.begin(), V.end());
      if (std::isfinite(p_setup) || std::isfinite(p_frame)) {
        os << "setup p = " << fmt(p_setup, "%.2f") << ", frame p = " << fmt(p_frame, "%.2f") << " (" << V.size()
           << " sizes).\n\n";
      } else {
        os << "none (" << V.size() << (V.size() == 1 ? " size, " : " sizes, ") << thousands(*lo) << "–"
           << thousands(*hi) << " vertices: a fit needs two sizes at least a factor " << kMinFitSpan << " apart).\n\n";
      }
    }
  }
  return os.str();
}

std::vector<fs::path> write_reports(const ExperimentSpec& spec, const fs::path& dir, int total_cells) {
  const std::vector<json> records = load_records(spec, dir);
  std::vector<fs::path> written;
  auto put = [&](const char* name, const std::string& text) {
    write_text_atomically(dir / name, text);
    written.push_back(dir / name);
  };
  put("summary.md", summary_markdown(spec, records, total_cells));
  for (const auto& r : spec.reports) {
    if (r == "table1") put("table1.md", table1_markdown(spec, records));
    if (r == "scaling") put("scaling.md", scaling_markdown(spec, records));
  }
  return written;
}

}  // namespace vfsd::sweep
