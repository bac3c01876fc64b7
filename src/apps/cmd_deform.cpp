// vfsd deform SCENARIO [--method M] [--amount λ] [--threads N] [-o OUT.(off|ply|obj|stl)] [--report R.json]
//             [--metrics a,b] [--field-distortion] [--space-map] [--stop-at-contact] [--no-contact-check]
//             [--refine [EPS]] [--max-vertices N] [--jacobian-normals] [--export-normals N.csv]
//             [--ply-quantities Q.ply] [--export-vdb F.vdb] [--vdb-voxel-size H]
//             [--central scenario|auto|none]
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/progress.h"
#include "deform/jacobian_normals.h"
#include "deform/tube_fatness.h"
#include "core/statistics.h"
#include "deform/central_boundary.h"
#include "sweep/deformation_report.h"
#include "mesh/io.h"
#include "methods/method_registry.h"
#include "metrics/mesh_quantities.h"
#include "metrics/metric_registry.h"
#include "metrics/static_contact.h"
#include "metrics/vdb_export.h"
#include "scenario/problem_builder.h"
#ifdef VFSD_HAVE_DATASETS
#include "datasets_gen/central_placement.h"
#endif

namespace vfsd::app {

namespace {
struct DeformOptions {
  std::string scenario;
  std::string method = "vfsd";
  std::string backend = "cpu";
  std::string precision = "float";
  double amount = 1.0;
  int threads = 0;
  int steps = 0;
  std::string output;
  std::string report;
  std::string ply_quantities;
  std::string export_vdb;
  double vdb_voxel_size = 0.0;
  bool quiet = false;
  std::vector<std::string> metrics = default_metric_names();
  bool field_distortion = false;
  bool stop_at_contact = false;
  bool no_contact_check = false;
  MetricOptions metric_options;
  double refine_epsilon = 1e-3;
  long long max_vertices = -1;  // -1: not given
  bool jacobian_normals = false;
  std::string export_normals;
  std::string central = "scenario";
};

/// The scenario's central boundary under --central (docs/method.md §4j): "scenario" keeps its
/// boundaries.central ("auto" there places one), "auto" places one unless the scenario gives a polygon,
/// "none" drops it. Returns the placement written to the report ("" for none).
std::string resolve_central(Scenario& s, const std::string& mode, const std::string& file) {
  if (mode == "none") {
    s.central.reset();
    s.central_auto = false;
    s.central_fraction.reset();
    return "";
  }
  if (s.central) return "scenario";
  if (mode != "auto" && !s.central_auto) return "";
#ifdef VFSD_HAVE_DATASETS
  try {
    s.central = datasets::place_central_boundary(load_scenario_mesh(s), s.inner, s.outer);
  } catch (const InvalidInput& e) {
    VFSD_THROW(InvalidInput, file, ": ", e.what());
  }
  s.central_auto = false;
  return "auto";
#else
  VFSD_THROW(InvalidInput, file, ": --central auto: this build has no plane slicing (datasets_gen)");
#endif
}

/// The report's "jacobian_normals" block and, with a path, the CSV of both normals (docs/design.md). F from the
/// deformer's backend where it integrates one (the GLSL compute shader), else from the CPU (docs/method.md §4i).
nlohmann::json jacobian_normals_block(const Problem& problem, Deformer& deformer, double amount,
                                      const DeformResult& result, int threads, const std::string& csv) {
  std::optional<JacobianNormals> backend = deformer.backend_jacobian_normals(amount);
  const JacobianNormals jn = backend ? std::move(*backend) : jacobian_normals(problem, amount, threads);
  const std::vector<double> angle = normal_angles(jn.normals, result.normals);
  std::vector<double> support;
  double amax = 0.0;
  int vmax = -1;
  for (std::size_t v = 0; v < angle.size(); ++v) {
    if (problem.regions.labels[v] == Region::Support) support.push_back(angle[v]);
    if (angle[v] > amax || vmax < 0) {
      amax = angle[v];
      vmax = static_cast<int>(v);
    }
  }
  constexpr double deg = 180.0 / M_PI;
  if (!csv.empty()) {
    std::string text = "vertex,region,mesh_nx,mesh_ny,mesh_nz,jacobian_nx,jacobian_ny,jacobian_nz,angle_deg\n";
    char buf[320];
    for (int v = 0; v < result.normals.rows(); ++v) {
      std::snprintf(buf, sizeof buf, "%d,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", v,
                    region_name(problem.regions.labels[v]), result.normals(v, 0), result.normals(v, 1),
                    result.normals(v, 2), jn.normals(v, 0), jn.normals(v, 1), jn.normals(v, 2), angle[v] * deg);
      text += buf;
    }
    write_text_atomically(csv, text);
  }
  return {{"angle_p95_deg", percentile(support, 0.95).value_or(0.0) * deg},
          {"angle_max_deg", amax * deg},
          {"angle_max_vertex", vmax},
          {"ms", jn.ms},
          {"mesh_normals_ms", result.normals_ms}};
}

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
  CLI::Option* backend_option =
      app->add_option("--backend", opt->backend, "vfsd backend: cpu or glsl")->capture_default_str();
  CLI::Option* precision_option =
      app->add_option("--precision", opt->precision, "glsl backend: float or double (needs fp64)")->capture_default_str();
  app->add_option("--amount,-a", opt->amount, "amount λ of the motion (1 = full)")->capture_default_str();
  app->add_option("--threads,-j", opt->threads, "worker threads (0 = all)")->capture_default_str()->check(non_negative());
  app->add_option("--steps", opt->steps, "kelvinlet: sub-steps per unit amount (0 = its default)")
      ->capture_default_str()
      ->check(non_negative());
  app->add_option("--output,-o", opt->output, "deformed mesh (.off .ply .obj .stl), written atomically");
  app->add_option("--report,-r", opt->report, "report JSON (docs/design.md, Report (JSON) keys), written atomically");
  app->add_option("--ply-quantities", opt->ply_quantities,
                  "deformed mesh as binary PLY with per-vertex/face quantities (docs/design.md, PLY quantities)");
  app->add_option("--export-vdb", opt->export_vdb,
                  "write the deformed shape's level set and, for VFSD methods, the velocity at t = 0 and 1 into one "
                  ".vdb, atomically (docs/design.md, OpenVDB outputs)");
  app->add_option("--vdb-voxel-size", opt->vdb_voxel_size,
                  "voxel size of --export-vdb in mesh units (default 0: rest bbox diagonal / 100)")
      ->check(non_negative());
  app->add_flag("--quiet,-q", opt->quiet, "print nothing on success");
  app->add_option("--metrics", opt->metrics, "comma-separated metrics of the report: " + joined(metric_names()))
      ->delimiter(',')
      ->capture_default_str();
  app->add_flag("--field-distortion", opt->field_distortion,
                "also compute the OpenVDB field distortion (harmonic extension for every method; seconds)");
  app->add_flag("--space-map", opt->metric_options.vfsd_space_map,
                "with --field-distortion and a VFSD method: sample the field's own flow (see metric.h caveat)");
  app->add_flag("--stop-at-contact", opt->stop_at_contact,
                "where the moving part would touch the static part, deform to just before the first contact "
                "(report key contact.stopped_at_contact) instead of refusing the motion");
  app->add_flag("--no-contact-check", opt->no_contact_check,
                "skip the search for contacts between the moving and the static part along the motion");
  CLI::Option* refine = app->add_option("--refine", opt->refine_epsilon,
                                        "vfsd: flow-adaptive refinement at λ = 1 to chord deviation EPS x bbox "
                                        "diagonal (default 1e-3; the scenario's \"refine\" block turns it on too)")
                           ->expected(0, 1)
                           ->default_str("1e-3");
  app->add_option("--max-vertices", opt->max_vertices, "with --refine: vertex budget (default 8 x the vertices)")
      ->check(non_negative());
  app->add_flag("--jacobian-normals", opt->jacobian_normals,
                "vfsd: also transport the rest normals by the deformation gradient and report their angle to the "
                "mesh normals");
  app->add_option("--central", opt->central,
                  "vfsd: central boundary (docs/method.md §4j): 'scenario' (its boundaries.central), 'auto' (place "
                  "one halfway by plane slicing unless the scenario gives one) or 'none'")
      ->check(CLI::IsMember({"scenario", "auto", "none"}))
      ->capture_default_str();
  app->add_option("--export-normals", opt->export_normals,
                  "vfsd: write mesh and Jacobian normals per vertex as CSV (implies --jacobian-normals)");
  return {app, [opt, refine, backend_option, precision_option] {
            // Path lines, normals and field samples report on a terminal's stderr only (core/progress.h).
            ProgressReporter progress(ProgressSettings{nullptr, progress_on_terminal()});
            ProgressScope progress_scope(progress);
            if (!opt->output.empty() && !is_supported_mesh_extension(opt->output))
              VFSD_THROW(InvalidInput, "--output '", opt->output, "': unknown mesh extension (use .off .ply .obj .stl)");
            VFSD_CHECK(std::isfinite(opt->amount), "--amount: must be finite, got ", opt->amount);
            VFSD_CHECK(opt->precision == "float" || opt->precision == "double", "--precision: 'float' or 'double', got '",
                       opt->precision, "'");
            // Options the method would ignore (an unknown method is named by make_deformer below).
            if (const MethodInfo* info = find_method(opt->method)) {
              const auto takes = [info](const char* o) {
                return std::find(info->options.begin(), info->options.end(), o) != info->options.end();
              };
              VFSD_CHECK(backend_option->count() == 0 || takes("backend"), "--backend: method '", opt->method,
                         "' has no backend to choose");
              VFSD_CHECK(precision_option->count() == 0 || (takes("precision") && (info->name == "vfsd-glsl" ||
                                                                                    opt->backend == "glsl")),
                         "--precision: only for the glsl backend (--backend glsl or -m vfsd-glsl)");
            }
            VFSD_CHECK(!opt->metric_options.vfsd_space_map || opt->field_distortion ||
                           std::find(opt->metrics.begin(), opt->metrics.end(), "field_distortion") != opt->metrics.end(),
                       "--space-map: only with --field-distortion (or --metrics field_distortion)");
            require_ply_extension(opt->ply_quantities, "--ply-quantities");
            require_vdb_export(opt->export_vdb, "--export-vdb");
            std::vector<std::string> metrics = opt->metrics;
            require_known_metrics(metrics, "--metrics");
            if (opt->field_distortion) metrics.push_back("field_distortion");
            Scenario scenario = load_scenario(opt->scenario);
            require_distinct_paths({{"scenario", opt->scenario}, {"the scenario's mesh", scenario.mesh}},
                                   {{"--output", opt->output},
                                    {"--report", opt->report},
                                    {"--ply-quantities", opt->ply_quantities},
                                    {"--export-vdb", opt->export_vdb},
                                    {"--export-normals", opt->export_normals}});
            const std::string placement = resolve_central(scenario, opt->central, opt->scenario);
            auto problem = build_problem(scenario);
            if (placement == "auto") {  // the same stages, with the placement the report names
              auto stages = std::make_shared<CentralStages>(*problem->central);
              stages->boundary.placement = "auto";
              problem->central = std::move(stages);
            }
            const auto& bd = problem->boundaries;
            const std::string fat = fat_tube_warning(bd.inner, bd.params.t_inner, bd.outer, bd.params.t_outer);
            if (!fat.empty()) std::cerr << "vfsd deform: " << opt->scenario << ": warning: " << fat << "\n";
            MethodOptions mo;
            mo.threads = opt->threads;
            mo.backend = opt->backend;
            mo.precision = opt->precision;
            mo.steps = opt->steps;
            const bool refining = refine->count() > 0 || opt->max_vertices >= 0 ||
                                  (problem->refine.has_value() && opt->method == "vfsd") ||
                                  opt->method == "vfsd-refined";
            std::string method = opt->method;
            if (refining) {
              VFSD_CHECK(method == "vfsd" || method == "vfsd-refined" || method == "vfsd-glsl", "--refine: method '",
                         method, "' is no VFSD method (use vfsd)");
              if (method == "vfsd-glsl") mo.backend = "glsl";
              method = "vfsd-refined";
              RefineSettings rs = problem->refine.value_or(RefineSettings{});
              if (refine->count() > 0) {
                VFSD_CHECK(std::isfinite(opt->refine_epsilon) && opt->refine_epsilon > 0, "--refine: epsilon must be > 0, got ",
                           opt->refine_epsilon);
                rs.epsilon = opt->refine_epsilon;
              }
              if (opt->max_vertices >= 0) rs.max_vertices = opt->max_vertices;
              mo.refine = rs;
            }
            const bool want_normals = opt->jacobian_normals || !opt->export_normals.empty();
            if (want_normals)
              VFSD_CHECK(is_space_deformation(method), "--jacobian-normals: method '", method,
                         "' is no space deformation (the baselines have no deformation gradient)");
            auto deformer = make_deformer(method, mo);
            DeformResult result;
            double amount = opt->amount;
            nlohmann::json contact = nullptr;
            try {
              deformer->prepare(problem);
              result = deformer->deform(amount);  // first: the pre-flight refuses for the amount asked
              // Contacts between the moving and the static part along λ ∈ [0, amount] (docs/method.md §6.14):
              // refused like the tube pre-flight, or stopped just before the first one.
              if (!opt->no_contact_check && amount != 0.0) {
                const ContactSettings& cs = opt->metric_options.contact;
                // On the mesh the method deforms (vfsd-refined: the refined one).
                const Problem& moving = deformer->result_problem() ? *deformer->result_problem() : *problem;
                const StaticContactChecker checker(moving.rest, moving.regions);
                const ContactSearch search = search_first_contact(
                    checker, [&](double a) { return deformer->deform(a).positions; }, amount, cs);
                contact = contact_json(checker, search);
                contact["requested_amount"] = opt->amount;
                contact["stopped_at_contact"] = false;
                contact["margin"] = cs.margin;
                if (search.contact) {
                  const double stop = std::max(0.0, search.lambda_safe / amount - cs.margin) * amount;
                  if (!opt->stop_at_contact)
                    VFSD_THROW(InvalidInput, describe_contact(checker, search),
                               "; --stop-at-contact deforms to amount ", stop);
                  amount = stop;
                  contact["stopped_at_contact"] = true;
                  result = deformer->deform(amount);
                }
              }
            } catch (const InvalidInput& e) {  // e.g. the pre-flight or contact refusal: name the scenario too
              VFSD_THROW(InvalidInput, opt->scenario, ": ", e.what());
            }
            // The one failure policy (deformation_report.h), as in compare and experiments.
            const std::string failure = result_failure(result, opt->method);
            const Problem& result_problem = deformer->result_problem() ? *deformer->result_problem() : *problem;
            if (!failure.empty()) {
              std::cerr << "vfsd deform: " << opt->scenario << ": " << failure << "; nothing written\n";
              return static_cast<int>(kWorkFailed);
            }
            nlohmann::json report = measured_report(result_problem, *deformer, amount, result, metrics,
                                                    opt->metric_options,
                                                    [&](double a) { return deformer->deform(a).positions; });
            report["contact"] = contact;
            if (want_normals)
              report["jacobian_normals"] =
                  jacobian_normals_block(result_problem, *deformer, amount, result, opt->threads, opt->export_normals);
            // Final check before anything is written (issue 9): no NaN/Inf reaches a file.
            require_finite_json(report, opt->report.empty() ? opt->scenario + ": report" : opt->report);
            if (!opt->output.empty()) write_mesh(opt->output, Mesh{result.positions, result_problem.rest.F});
            std::vector<std::string> left_out;
            if (!opt->ply_quantities.empty()) {
              QuantityInput qi;
              qi.rest = &result_problem.rest;
              qi.deformed = &result.positions;
              qi.problem = &result_problem;
              qi.amount = amount;
              qi.space_deformation = is_space_deformation(deformer->method());
              left_out = write_quantities_ply(opt->ply_quantities, qi);
            }
            std::optional<VdbExport> vdb;
            if (!opt->export_vdb.empty()) {
              VdbExportSettings vs;
              vs.voxel_size = opt->vdb_voxel_size;
              vdb = write_shape_vdb(opt->export_vdb,
                                    shape_vdb_input(result_problem, result.positions, amount, method,
                                                    is_space_deformation(deformer->method())),
                                    vs);
              report["vdb_export"] = vdb_export_json(*vdb);
            }
            if (!opt->report.empty()) write_text_atomically(opt->report, report.dump(2) + "\n");
            if (!opt->quiet) {
              std::cout << summarize_report(report);
              if (!opt->ply_quantities.empty()) print_ply_quantities_line(std::cout, opt->ply_quantities, left_out);
              if (vdb) std::cout << describe_vdb_export(*vdb);
              if (want_normals) {
                const auto& j = report["jacobian_normals"];
                std::cout << "  jacobian normals vs mesh normals: angle p95 (support) " << j["angle_p95_deg"].get<double>()
                          << " deg, max " << j["angle_max_deg"].get<double>() << " deg; " << j["ms"].get<double>()
                          << " ms (mesh normals " << j["mesh_normals_ms"].get<double>() << " ms)\n";
              }
            }
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
