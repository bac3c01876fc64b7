// vfsd metrics REST DEFORMED [--scenario S] [--json OUT.json] [--vdb DIR] [--voxel-size H]
//                            [--export-intersections F.ply] [--metrics a,b] [--no-field] [--amount λ] [--method M]
//                            [--ply-quantities Q.ply] [--export-vdb F.vdb]
#include <cmath>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/progress.h"
#include "sweep/deformation_report.h"
#include "mesh/io.h"
#include "methods/method_registry.h"
#include "metrics/fold_attribution.h"
#include "metrics/mesh_quantities.h"
#include "metrics/metric_registry.h"
#include "metrics/vdb_export.h"
#include "scenario/problem_builder.h"

namespace vfsd::app {

namespace {
struct MetricsOptions {
  std::string rest, deformed, scenario, json, vdb, export_ply, ply_quantities, export_vdb;
  double voxel_size = 0.0;
  double amount = 1.0;
  std::string method;
  bool quiet = false;
  bool no_field = false;
  /// Every default metric and the field distortion (the point of measuring a pair of files).
  std::vector<std::string> metrics = [] {
    auto names = default_metric_names();
    names.push_back("field_distortion");
    names.push_back("static_contact");
    names.push_back("attribution");
    return names;
  }();
};
}  // namespace

Command add_metrics_command(CLI::App& root) {
  auto opt = std::make_shared<MetricsOptions>();
  CLI::App* app = root.add_subcommand("metrics", "Measure a deformation: volume, self-intersections, region checks, "
                                                 "surface and field distortion (docs/design.md, Report (JSON) keys)");
  app->add_option("rest", opt->rest, "rest mesh (.off .ply .obj .stl or builtin:...)")->required();
  app->add_option("deformed", opt->deformed, "deformed mesh with the same vertices in the same order and the same faces")
      ->required();
  app->add_option("--scenario,-s", opt->scenario, "scenario JSON: its regions enable the handle/fixed checks and support statistics");
  app->add_option("--json,-o", opt->json, "write the metrics JSON here (atomically)");
  app->add_option("--vdb", opt->vdb, "write det_F.vdb, conformal.vdb and isometric.vdb into this folder");
  app->add_option("--voxel-size", opt->voxel_size, "field voxel size in mesh units (default: bbox diagonal / 100)")
      ->check(non_negative());
  app->add_option("--export-intersections", opt->export_ply,
                  "write a PLY of the deformed mesh with intersecting faces coloured: without --scenario new red, at "
                  "rest orange; with it by cause (collision red, discretisation blue, rest-adjacent orange, other "
                  "magenta, at rest only yellow)");
  CLI::Option* metrics_option = app->add_option("--metrics", opt->metrics, "comma-separated metrics (registry names)")
      ->delimiter(',')
      ->capture_default_str();
  app->add_flag("--no-field", opt->no_field, "skip the OpenVDB field distortion");
  app->add_option("--amount,-a", opt->amount,
                  "with --scenario: the amount the deformed mesh was made with (the flow for the chord deviation)")
      ->capture_default_str();
  app->add_option("--method,-m", opt->method,
                  "the method that made the deformed mesh: a space deformation (vfsd) gets chord deviations");
  app->add_option("--ply-quantities", opt->ply_quantities,
                  "deformed mesh as binary PLY with per-vertex/face quantities (docs/design.md, PLY quantities)");
  app->add_option("--export-vdb", opt->export_vdb,
                  "write the deformed shape's level set and, with --scenario and a VFSD --method, the velocity at "
                  "t = 0 and 1 into one .vdb, atomically (docs/design.md, OpenVDB outputs; voxel size --voxel-size)");
  app->add_flag("--quiet,-q", opt->quiet, "print nothing on success");
  return {app, [opt, metrics_option] {
            // Path lines, normals and field samples report on a terminal's stderr only (core/progress.h).
            ProgressReporter progress(ProgressSettings{nullptr, progress_on_terminal()});
            ProgressScope progress_scope(progress);
            if (!opt->export_ply.empty())
              VFSD_CHECK(std::filesystem::path(opt->export_ply).extension() == ".ply", "--export-intersections '",
                         opt->export_ply, "': must end in .ply");
            require_ply_extension(opt->ply_quantities, "--ply-quantities");
            require_vdb_export(opt->export_vdb, "--export-vdb");
            // The default list holds field_distortion, which --no-field drops; asked for by name, it is a contradiction.
            VFSD_CHECK(!opt->no_field || metrics_option->count() == 0 ||
                           std::find(opt->metrics.begin(), opt->metrics.end(), "field_distortion") == opt->metrics.end(),
                       "--no-field and --metrics field_distortion: pick one");
            require_distinct_paths({{"rest", opt->rest}, {"deformed", opt->deformed}, {"--scenario", opt->scenario}},
                                   {{"--json", opt->json},
                                    {"--export-intersections", opt->export_ply},
                                    {"--ply-quantities", opt->ply_quantities},
                                    {"--export-vdb", opt->export_vdb}});
            const Mesh rest = load_mesh(opt->rest);
            const Mesh deformed = load_mesh(opt->deformed);
            VFSD_CHECK(deformed.num_vertices() == rest.num_vertices(), opt->deformed, ": ", deformed.num_vertices(),
                       " vertices, but ", opt->rest, " has ", rest.num_vertices(),
                       " (the deformed mesh must keep the rest vertex order)");
            VFSD_CHECK(deformed.num_faces() == rest.num_faces(), opt->deformed, ": ", deformed.num_faces(),
                       " faces, but ", opt->rest, " has ", rest.num_faces());
            for (int f = 0; f < rest.num_faces(); ++f)
              VFSD_CHECK(deformed.F.row(f) == rest.F.row(f), opt->deformed, ": face ", f, " is (", deformed.F(f, 0), ", ",
                         deformed.F(f, 1), ", ", deformed.F(f, 2), "), but in ", opt->rest, " it is (", rest.F(f, 0),
                         ", ", rest.F(f, 1), ", ", rest.F(f, 2), ") (vertex order or connectivity differs)");
            require_known_metrics(opt->metrics, "--metrics");
            std::vector<std::string> metrics;
            for (const auto& m : opt->metrics)
              if (!(opt->no_field && m == "field_distortion")) metrics.push_back(m);
            std::shared_ptr<Problem> problem;
            if (!opt->scenario.empty()) problem = build_problem(load_scenario(opt->scenario), rest);
            MetricOptions options;
            options.field.voxel_size = opt->voxel_size;
            options.field.vdb_dir = opt->vdb;
            MetricInput in;
            in.rest = &rest;
            in.deformed = &deformed.V;
            in.regions = problem ? &problem->regions : nullptr;
            VFSD_CHECK(std::isfinite(opt->amount), "--amount: must be finite, got ", opt->amount);
            if (!opt->method.empty()) {
              const MethodInfo* info = find_method(opt->method);
              VFSD_CHECK(info != nullptr, "--method: unknown method '", opt->method, "'");
              in.space_deformation = info->kind == MethodKind::SpaceDeformation;
            }
            if (problem) {
              in.problem = problem.get();
              in.amount = opt->amount;
            }
            const nlohmann::json j = compute_metrics(metrics, in, options);
            nlohmann::json doc = {{"rest", opt->rest},
                                  {"deformed", opt->deformed},
                                  {"scenario", opt->scenario.empty() ? nlohmann::json(nullptr) : nlohmann::json(opt->scenario)},
                                  {"vertices", rest.num_vertices()},
                                  {"faces", rest.num_faces()},
                                  {"metrics", j}};
            require_finite_json(doc, opt->json.empty() ? opt->deformed + ": metrics" : opt->json);  // before any write
            bool exported = false;
            if (!opt->export_ply.empty()) {
              SelfIntersectionSettings keep = options.intersections;
              keep.keep_pairs = true;
              const SelfIntersectionMetrics si = evaluate_self_intersections(rest, deformed.V, keep);
              if (si.available) {
                ColoredMesh cm;
                if (problem) {  // by cause (fold_attribution.h)
                  cm = attribution_highlight_mesh(rest.F, deformed.V,
                                                  attribute_folds(si, attribution_input(in), options.attribution),
                                                  si.rest_pair_list);
                } else {
                  cm = intersection_highlight_mesh(rest.F, deformed.V, si);
                }
                write_colored_ply(opt->export_ply, cm.mesh, cm.vertex_colors);
                exported = true;
              }
            }
            std::vector<std::string> left_out;
            if (!opt->ply_quantities.empty()) {
              QuantityInput qi;
              qi.rest = &rest;
              qi.deformed = &deformed.V;
              qi.problem = problem.get();  // det_f_error needs the scenario, --method vfsd and --amount
              if (problem) qi.amount = opt->amount;
              qi.space_deformation = in.space_deformation;
              left_out = write_quantities_ply(opt->ply_quantities, qi);
            }
            std::optional<VdbExport> vdb;
            if (!opt->export_vdb.empty()) {
              VdbExportSettings vs;
              vs.voxel_size = opt->voxel_size;
              VdbExportInput vi;
              if (problem) {
                vi = shape_vdb_input(*problem, deformed.V, opt->amount, opt->method, in.space_deformation);
                if (opt->method.empty())
                  vi.velocity_unavailable = "no --method (the velocity is VFSD's field: pass --method vfsd)";
              } else {
                vi.rest = &rest.V;
                vi.deformed = &deformed.V;
                vi.faces = &rest.F;
                vi.velocity_unavailable = "no --scenario (the velocity field needs its boundaries and motion)";
              }
              vdb = write_shape_vdb(opt->export_vdb, vi, vs);
              doc["vdb_export"] = vdb_export_json(*vdb);
            }
            if (!opt->json.empty()) write_text_atomically(opt->json, doc.dump(2) + "\n");
            if (!opt->quiet) {
              std::cout << opt->rest << " -> " << opt->deformed << "  (" << rest.num_vertices() << " vertices, "
                        << rest.num_faces() << " faces)\n"
                        << summarize_metrics(j);
              if (!opt->export_ply.empty() && !exported)
                std::cout << "  (no intersection PLY written: self-intersections unavailable)\n";
              if (!opt->ply_quantities.empty()) print_ply_quantities_line(std::cout, opt->ply_quantities, left_out);
              if (vdb) std::cout << describe_vdb_export(*vdb);
            }
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
