// vfsd deform SCENARIO [--method M] [--amount λ] [--threads N] [-o OUT.(off|ply|obj|stl)] [--report R.json]
//             [--metrics a,b] [--field-distortion] [--space-map] [--ply-quantities Q.ply]
#include <cmath>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "deform/tube_fatness.h"
#include "sweep/deformation_report.h"
#include "mesh/io.h"
#include "methods/method_registry.h"
#include "metrics/mesh_quantities.h"
#include "metrics/metric_registry.h"
#include "scenario/problem_builder.h"

namespace vfsd::app {

namespace {
struct DeformOptions {
  std::string scenario;
  std::string method = "vfsd";
  std::string backend = "cpu";
  std::string precision = "float";
  double amount = 1.0;
  int threads = 0;
  std::string output;
  std::string report;
  std::string ply_quantities;
  bool quiet = false;
  std::vector<std::string> metrics = default_metric_names();
  bool field_distortion = false;
  MetricOptions metric_options;
};

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

Command add_deform_command(CLI::App& root) {
  auto opt = std::make_shared<DeformOptions>();
  CLI::App* app = root.add_subcommand("deform", "Deform a scenario's mesh with one method");
  app->add_option("scenario", opt->scenario, "scenario JSON file")->required();
  app->add_option("--method,-m", opt->method, "method: " + joined(method_names()))->capture_default_str();
  app->add_option("--backend", opt->backend, "vfsd backend: cpu or glsl")->capture_default_str();
  app->add_option("--precision", opt->precision, "glsl backend: float or double (needs fp64)")->capture_default_str();
  app->add_option("--amount,-a", opt->amount, "amount λ of the motion (1 = full)")->capture_default_str();
  app->add_option("--threads,-j", opt->threads, "worker threads (0 = all)")->capture_default_str()->check(CLI::NonNegativeNumber);
  app->add_option("--output,-o", opt->output, "deformed mesh (.off .ply .obj .stl), written atomically");
  app->add_option("--report,-r", opt->report, "report JSON (docs/design.md, Report (JSON) keys), written atomically");
  app->add_option("--ply-quantities", opt->ply_quantities,
                  "deformed mesh as binary PLY with per-vertex/face quantities (docs/design.md, PLY quantities)");
  app->add_flag("--quiet,-q", opt->quiet, "print nothing on success");
  app->add_option("--metrics", opt->metrics, "comma-separated metrics of the report: " + joined(metric_names()))
      ->delimiter(',')
      ->capture_default_str();
  app->add_flag("--field-distortion", opt->field_distortion,
                "also compute the OpenVDB field distortion (harmonic extension for every method; seconds)");
  app->add_flag("--space-map", opt->metric_options.vfsd_space_map,
                "with --field-distortion and a VFSD method: sample the field's own flow (see metric.h caveat)");
  return {app, [opt] {
            if (!opt->output.empty() && !is_supported_mesh_extension(opt->output))
              VFSD_THROW(InvalidInput, "--output '", opt->output, "': unknown mesh extension (use .off .ply .obj .stl)");
            VFSD_CHECK(std::isfinite(opt->amount), "--amount: must be finite, got ", opt->amount);
            require_ply_extension(opt->ply_quantities, "--ply-quantities");
            std::vector<std::string> metrics = opt->metrics;
            require_known_metrics(metrics, "--metrics");
            if (opt->field_distortion) metrics.push_back("field_distortion");
            const Scenario scenario = load_scenario(opt->scenario);
            auto problem = build_problem(scenario);
            const auto& bd = problem->boundaries;
            const std::string fat = fat_tube_warning(bd.inner, bd.params.t_inner, bd.outer, bd.params.t_outer);
            if (!fat.empty()) std::cerr << "vfsd deform: " << opt->scenario << ": warning: " << fat << "\n";
            MethodOptions mo;
            mo.threads = opt->threads;
            mo.backend = opt->backend;
            mo.precision = opt->precision;
            auto deformer = make_deformer(opt->method, mo);
            DeformResult result;
            try {
              deformer->prepare(problem);
              result = deformer->deform(opt->amount);
            } catch (const InvalidInput& e) {  // e.g. the pre-flight refusal: name the scenario too
              VFSD_THROW(InvalidInput, opt->scenario, ": ", e.what());
            }
            // The one failure policy (deformation_report.h), as in compare and experiments.
            const std::string failure = result_failure(result, opt->method);
            if (!failure.empty()) {
              std::cerr << "vfsd deform: " << opt->scenario << ": " << failure << "; nothing written\n";
              return static_cast<int>(kWorkFailed);
            }
            const nlohmann::json report =
                measured_report(*problem, *deformer, opt->amount, result, metrics, opt->metric_options);
            // Final check before anything is written (issue 9): no NaN/Inf reaches a file.
            require_finite_json(report, opt->report.empty() ? opt->scenario + ": report" : opt->report);
            if (!opt->output.empty()) write_mesh(opt->output, Mesh{result.positions, problem->rest.F});
            std::vector<std::string> left_out;
            if (!opt->ply_quantities.empty()) {
              QuantityInput qi;
              qi.rest = &problem->rest;
              qi.deformed = &result.positions;
              qi.problem = problem.get();
              qi.amount = opt->amount;
              qi.space_deformation = is_space_deformation(deformer->method());
              left_out = write_quantities_ply(opt->ply_quantities, qi);
            }
            if (!opt->report.empty()) write_text_atomically(opt->report, report.dump(2) + "\n");
            if (!opt->quiet) {
              std::cout << summarize_report(report);
              if (!opt->ply_quantities.empty()) print_ply_quantities_line(std::cout, opt->ply_quantities, left_out);
            }
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
