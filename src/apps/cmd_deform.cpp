// vfsd deform SCENARIO [--method M] [--amount λ] [--threads N] [-o OUT.(off|ply|obj|stl)] [--report R.json]
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "methods/method_registry.h"
#include "apps/report.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "deform/tube_fatness.h"
#include "mesh/io.h"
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
  bool quiet = false;
  MetricsSelection metrics;
};
}  // namespace

Command add_deform_command(CLI::App& root) {
  auto opt = std::make_shared<DeformOptions>();
  CLI::App* app = root.add_subcommand("deform", "Deform a scenario's mesh with one method");
  app->add_option("scenario", opt->scenario, "scenario JSON file")->required();
  app->add_option("--method,-m", opt->method, "method: vfsd, vfsd-glsl, membrane, thin-plate, minimal-variation, lse, arap, sr-arap, spokes-rims")
      ->capture_default_str();
  app->add_option("--backend", opt->backend, "vfsd backend: cpu or glsl")->capture_default_str();
  app->add_option("--precision", opt->precision, "glsl backend: float or double (needs fp64)")->capture_default_str();
  app->add_option("--amount,-a", opt->amount, "amount λ of the motion (1 = full)")->capture_default_str();
  app->add_option("--threads,-j", opt->threads, "worker threads (0 = all)")->capture_default_str()->check(CLI::NonNegativeNumber);
  app->add_option("--output,-o", opt->output, "deformed mesh (.off .ply .obj .stl), written atomically");
  app->add_option("--report,-r", opt->report, "report JSON (DESIGN.md keys), written atomically");
  app->add_flag("--quiet,-q", opt->quiet, "print nothing on success");
  app->add_flag("--field-distortion", opt->metrics.field_distortion,
                "also compute the OpenVDB field distortion (harmonic extension for every method; seconds)");
  app->add_flag("--space-map", opt->metrics.vfsd_space_map,
                "with --field-distortion and a VFSD method: sample the field's own flow (see report.h caveat)");
  return {app, [opt] {
            if (!opt->output.empty() && !is_supported_mesh_extension(opt->output))
              VFSD_THROW(InvalidInput, "--output '", opt->output, "': unknown mesh extension (use .off .ply .obj .stl)");
            VFSD_CHECK(std::isfinite(opt->amount), "--amount: must be finite, got ", opt->amount);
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
            nlohmann::json report = make_report(*problem, *deformer, opt->amount, result);
            add_metrics(report, *problem, result.positions, opt->metrics);
            if (result.integration && result.integration->band_violations > 0) {
              std::cerr << "vfsd deform: " << opt->scenario << ": " << result.integration->band_violations
                        << " support vertices ended inside a tube (the tubes nearly touch); nothing written\n";
              return static_cast<int>(kWorkFailed);
            }
            // Final check before anything is written (issue 9): no NaN/Inf reaches a file.
            require_finite_result(result, opt->method);
            require_finite_json(report, opt->report.empty() ? opt->scenario + ": report" : opt->report);
            if (!opt->output.empty()) {
              Mesh out{result.positions, problem->rest.F};
              write_mesh(opt->output, out);
            }
            if (!opt->report.empty()) write_text_atomically(opt->report, report.dump(2) + "\n");
            if (!opt->quiet) std::cout << summarize_report(report);
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
