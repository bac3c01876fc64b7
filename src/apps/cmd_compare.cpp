// vfsd compare SCENARIO [--methods a,b,..] [--amounts 0.25,0.5,1] [--threads N] -o DIR
// Runs every method on one scenario, prints one table, writes DIR/<method>_<amount>.off, one report
// JSON per cell (DIR/<method>_<amount>.json) and DIR/compare.csv, all atomically. A method that fails
// shows its error in its row; the others still run; the exit code is then 1.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command.h"
#include "methods/method_registry.h"
#include "apps/report.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "mesh/io.h"
#include "scenario/problem_builder.h"

namespace vfsd::app {

namespace {

struct CompareOptions {
  std::string scenario;
  std::vector<std::string> methods;
  std::vector<double> amounts = {0.25, 0.5, 1.0};
  int threads = 0;
  std::string output;
};

struct Cell {
  std::string method;
  double amount = 0.0;
  bool ok = false;
  std::string error;
  nlohmann::json report;
};

std::string amount_tag(double a) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", a);
  return buf;
}

/// report["metrics"] value at a '/'-separated path, or null when absent.
nlohmann::json metric(const nlohmann::json& report, const std::string& path) {
  if (!report.contains("metrics")) return nullptr;
  const nlohmann::json* j = &report["metrics"];
  std::stringstream ss(path);
  std::string key;
  while (std::getline(ss, key, '/')) {
    if (!j->is_object() || !j->contains(key)) return nullptr;
    j = &(*j)[key];
  }
  return *j;
}

std::string fmt(const nlohmann::json& v, const char* format) {
  if (!v.is_number()) return "n/a";
  char buf[48];
  if (v.is_number_integer())
    std::snprintf(buf, sizeof buf, "%lld", v.get<long long>());
  else
    std::snprintf(buf, sizeof buf, format, v.get<double>());
  return buf;
}

std::string csv_value(const nlohmann::json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.10g", v.get<double>());
    return buf;
  }
  return "";
}

std::string csv_quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

// Columns of the table and the CSV: (header, metrics path, printf format).
struct Column {
  const char* header;
  const char* path;
  const char* format;
};
constexpr Column kColumns[] = {
    {"dV/V %", "volume_change_pct", "%.4f"},
    {"new SI", "self_intersections_new", "%.0f"},
    {"rigid err", "handle_rigidity_error", "%.2e"},
    {"conf p95", "surface_distortion/conformal_p95", "%.4f"},
    {"|det-1|", "field_distortion/det_abs_err_mean", "%.2e"},
};

}  // namespace

Command add_compare_command(CLI::App& root) {
  auto opt = std::make_shared<CompareOptions>();
  CLI::App* app = root.add_subcommand("compare", "Run every method on one scenario and compare them in one table");
  app->add_option("scenario", opt->scenario, "scenario JSON file")->required();
  app->add_option("--methods", opt->methods, "comma-separated methods (default: all of this build)")->delimiter(',');
  app->add_option("--amounts", opt->amounts, "comma-separated amounts λ of the motion")
      ->delimiter(',')
      ->capture_default_str();
  app->add_option("--threads,-j", opt->threads, "worker threads (0 = all)")->capture_default_str()->check(CLI::NonNegativeNumber);
  app->add_option("--output,-o", opt->output, "output folder (created if missing)")->required();
  return {app, [opt] {
            VFSD_CHECK(!opt->amounts.empty(), "--amounts: at least one amount");
            for (double a : opt->amounts) VFSD_CHECK(std::isfinite(a), "--amounts: must be finite, got ", a);
            std::vector<std::string> methods = opt->methods.empty() ? method_names() : opt->methods;
            MethodOptions mo;
            mo.threads = opt->threads;
            for (const auto& m : methods) make_deformer(m, mo);  // unknown names are bad usage (exit 2), before any work
            const Scenario scenario = load_scenario(opt->scenario);
            auto problem = build_problem(scenario);
            const std::filesystem::path dir(opt->output);
            std::error_code ec;
            std::filesystem::create_directories(dir, ec);
            if (ec || !std::filesystem::is_directory(dir))
              VFSD_THROW(IoError, "--output '", opt->output, "': cannot create folder (", ec.message(), ")");

            std::vector<Cell> cells;
            std::vector<std::pair<std::string, double>> setup;  // per method
            for (const auto& name : methods) {
              auto deformer = make_deformer(name, mo);
              try {
                deformer->prepare(problem);
              } catch (const std::exception& e) {
                for (double a : opt->amounts) cells.push_back({name, a, false, std::string("prepare: ") + e.what(), {}});
                continue;
              }
              for (double a : opt->amounts) {
                Cell c{name, a, false, "", {}};
                try {
                  const DeformResult r = deformer->deform(a);
                  c.report = make_report(*problem, *deformer, a, r);
                  add_metrics(c.report, *problem, r.positions);
                  if (r.integration && r.integration->band_violations > 0) {
                    c.error = std::to_string(r.integration->band_violations) +
                              " support vertices ended inside a tube (the tubes nearly touch); mesh not written";
                  } else {
                    const std::string stem = name + "_" + amount_tag(a);
                    require_finite_json(c.report, (dir / (stem + ".json")).string());  // nothing non-finite is written
                    write_mesh(dir / (stem + ".off"), Mesh{r.positions, problem->rest.F});
                    write_text_atomically(dir / (stem + ".json"), c.report.dump(2) + "\n");
                    c.ok = true;
                  }
                } catch (const std::exception& e) {
                  c.error = e.what();
                }
                cells.push_back(std::move(c));
              }
            }

            // Table.
            std::ostringstream out;
            char line[512];
            out << scenario.name << ": " << problem->rest.num_vertices() << " vertices, " << problem->rest.num_faces()
                << " faces, support " << problem->regions.count(Region::Support) << "\n";
            std::snprintf(line, sizeof line, "%-18s %6s", "method", "amount");
            out << line;
            for (const auto& col : kColumns) {
              std::snprintf(line, sizeof line, " %10s", col.header);
              out << line;
            }
            std::snprintf(line, sizeof line, " %10s %10s\n", "setup ms", "frame ms");
            out << line;
            std::ostringstream csv;
            csv << "scenario,method,amount,status";
            for (const auto& col : kColumns) csv << "," << col.path;
            csv << ",setup_ms,deform_ms,normals_ms,error\n";
            bool failed = false;
            for (const Cell& c : cells) {
              std::snprintf(line, sizeof line, "%-18s %6s", c.method.c_str(), amount_tag(c.amount).c_str());
              out << line;
              csv << csv_quote(scenario.name) << "," << c.method << "," << amount_tag(c.amount) << ","
                  << (c.ok ? "ok" : "failed");
              if (!c.ok && c.report.is_null()) {
                out << "  FAILED: " << c.error << "\n";
              } else {
                for (const auto& col : kColumns) {
                  std::snprintf(line, sizeof line, " %10s", fmt(metric(c.report, col.path), col.format).c_str());
                  out << line;
                }
                const auto& t = c.report["timing_ms"];
                std::snprintf(line, sizeof line, " %10.2f %10.3f", t["setup"].get<double>(), t["deform"].get<double>());
                out << line;
                if (!c.ok) out << "  FAILED: " << c.error;
                out << "\n";
              }
              for (const auto& col : kColumns) csv << "," << csv_value(metric(c.report, col.path));
              if (c.report.is_null()) {
                csv << ",,,";
              } else {
                const auto& t = c.report["timing_ms"];
                csv << "," << csv_value(t["setup"]) << "," << csv_value(t["deform"]) << "," << csv_value(t["normals"]);
              }
              csv << "," << (c.ok ? "" : csv_quote(c.error)) << "\n";
              failed = failed || !c.ok;
            }
            write_text_atomically(dir / "compare.csv", csv.str());
            std::cout << out.str();
            std::cout << "wrote " << (dir / "compare.csv").string() << " and one mesh and report per cell\n";
            return static_cast<int>(failed ? kWorkFailed : kOk);
          }};
}

}  // namespace vfsd::app
