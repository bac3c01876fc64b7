// vfsd render MESH_OR_SCENARIO [--deformed MESH] [--color labels|distortion|area|displacement|none]
//             [--width W --height H] [--view x,y,z] [--up x,y,z] [--zoom f] [--no-boundaries] -o IMG.png
// Renders a mesh, or a scenario's mesh with its implicit boundaries as tubes, the knob as a stick and
// the joint as a sphere, coloured by region or by a per-vertex heat map (with a colour bar), into a
// PNG (written atomically). With --deformed the deformed mesh is drawn with colours computed on the
// rest mesh, and the inner tube and the knob are moved by the scenario's motion (amount --amount).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/errors.h"
#include "mesh/builtin.h"
#include "mesh/io.h"
#include "render/colormap.h"
#include "render/engine.h"
#include "render/quantities.h"
#include "scenario/problem_builder.h"

namespace vfsd::app {

namespace {

struct RenderOptions {
  std::string input;
  std::string deformed;
  std::string color;
  std::string colormap;
  std::vector<double> range;
  int width = 800, height = 600;
  int samples = 8;
  std::vector<double> view, up, eye, target;
  double zoom = 1.0;
  double fov = 30.0;
  std::string fit = "auto";
  std::string fit_mesh;
  bool no_boundaries = false;
  bool mark_bands = false;
  bool control_points = false;
  double tube_radius = 0.0;
  double amount = 1.0;
  std::string title, caption;
  std::string engine = "auto";
  std::string output;
  bool quiet = false;
};

Eigen::Vector3d vec3(const std::vector<double>& v, const char* option) {
  VFSD_CHECK(v.size() == 3, option, ": expected x,y,z (3 numbers), got ", v.size());
  const Eigen::Vector3d r(v[0], v[1], v[2]);
  VFSD_CHECK(r.allFinite(), option, ": values must be finite");
  return r;
}

/// The p-quantile of `v` (nearest rank); 0 for an empty vector.
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

bool is_scenario(const std::string& path) {
  return std::filesystem::path(path).extension() == ".json";
}

}  // namespace

Command add_render_command(CLI::App& root) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* app = root.add_subcommand("render", "Render a mesh or a scenario (boundaries, knob, joint, regions, heat maps) to PNG");
  app->add_option("input", opt->input, "mesh file (.off .ply .obj .stl), builtin:NAME?.. spec, or scenario .json")->required();
  app->add_option("--deformed,-d", opt->deformed, "deformed mesh (same vertices as the rest mesh) to draw instead");
  app->add_option("--color,-c", opt->color,
                  "labels (regions; scenario only), distortion (conformal sigma1/sigma2), area (A'/A), displacement, none "
                  "(default: labels for a scenario, none for a mesh)");
  app->add_option("--colormap", opt->colormap, "viridis, diverging, heat (default: by --color)");
  app->add_option("--range", opt->range, "heat-map range lo,hi (default: the data's)")->delimiter(',');
  app->add_option("--width,-W", opt->width, "image width in pixels")->capture_default_str();
  app->add_option("--height,-H", opt->height, "image height in pixels")->capture_default_str();
  app->add_option("--samples", opt->samples, "MSAA samples (1 = none)")->capture_default_str();
  app->add_option("--view", opt->view, "view direction x,y,z (from the eye towards the object)")->delimiter(',');
  app->add_option("--up", opt->up, "up vector x,y,z")->delimiter(',');
  app->add_option("--zoom", opt->zoom, "zoom factor (> 1 closer)")->capture_default_str();
  app->add_option("--fov", opt->fov, "vertical field of view in degrees")->capture_default_str();
  app->add_option("--eye", opt->eye, "explicit camera position x,y,z (with --target)")->delimiter(',');
  app->add_option("--target", opt->target, "explicit camera target x,y,z (with --eye)")->delimiter(',');
  app->add_option("--fit", opt->fit, "fit the camera to: rest, shown, both (rest and shown), moving (the non-fixed regions, rest and shown); default: both with --deformed, else shown")->capture_default_str();
  app->add_option("--fit-mesh", opt->fit_mesh, "fit the camera to this mesh instead (same camera across images)");
  app->add_flag("--no-boundaries", opt->no_boundaries, "do not draw the boundary tubes, the knob and the joint");
  app->add_flag("--control-points", opt->control_points, "mark the boundaries' control points with balls");
  app->add_flag("--mark-bands", opt->mark_bands, "mark the vertices inside the boundary tubes with dots");
  app->add_option("--tube-radius", opt->tube_radius, "tube radius in mesh units (default: max(t, 0.4% of the diagonal))");
  app->add_option("--amount,-a", opt->amount, "amount of the motion applied to the inner tube and knob with --deformed")
      ->capture_default_str();
  app->add_option("--title", opt->title, "text at the top left");
  app->add_option("--caption", opt->caption, "text at the bottom");
  app->add_option("--engine", opt->engine, "render engine: auto, gl, osmesa, egl, null")->capture_default_str();
  app->add_option("--output,-o", opt->output, "output PNG, written atomically")->required();
  app->add_flag("--quiet,-q", opt->quiet, "print nothing on success");
  return {app, [opt] {
            using namespace render;
            VFSD_CHECK(std::filesystem::path(opt->output).extension() == ".png", "--output '", opt->output,
                       "': must end in .png");
            VFSD_CHECK(opt->width >= 16 && opt->height >= 16 && opt->width <= 8192 && opt->height <= 8192,
                       "--width/--height: must be in 16..8192");
            VFSD_CHECK(opt->fit == "auto" || opt->fit == "rest" || opt->fit == "shown" || opt->fit == "both" ||
                           opt->fit == "moving",
                       "--fit: '", opt->fit, "' (valid: rest, shown, both, moving)");
            VFSD_CHECK(opt->range.empty() || (opt->range.size() == 2 && opt->range[1] > opt->range[0]),
                       "--range: expected lo,hi with lo < hi");
            VFSD_CHECK(opt->eye.empty() == opt->target.empty(), "--eye and --target go together");
            // The engine first: an unknown name is bad usage, a missing GL context a failure with a message.
            std::unique_ptr<Engine> engine = make_engine(opt->engine);

            const bool scenario_input = is_scenario(opt->input);
            std::optional<Scenario> scenario;
            std::shared_ptr<Problem> problem;
            Mesh rest;
            if (scenario_input) {
              scenario = load_scenario(opt->input);
              problem = build_problem(*scenario);
              rest = problem->rest;
            } else {
              rest = is_builtin_spec(opt->input) ? make_builtin_mesh(opt->input) : read_mesh(opt->input);
            }
            Positions shown = rest.V;
            if (!opt->deformed.empty()) {
              const Mesh d = read_mesh(opt->deformed);
              VFSD_CHECK(d.num_vertices() == rest.num_vertices(), "--deformed '", opt->deformed, "': ", d.num_vertices(),
                         " vertices, the rest mesh has ", rest.num_vertices());
              shown = d.V;
            }
            const bool deformed = !opt->deformed.empty();
            const std::string color = opt->color.empty() ? (scenario_input ? "labels" : "none") : opt->color;
            const double diag = bounding_box_diagonal(rest.V);

            Scene scene;
            scene.V = shown;
            scene.F = rest.F;
            scene.title = opt->title;
            scene.caption = opt->caption;
            if (color == "labels") {
              VFSD_CHECK(problem, "--color labels: needs a scenario (regions come from its boundaries)");
              for (Region r : problem->regions.labels) scene.vertex_colors.push_back(region_color(r));
            } else if (color == "distortion" || color == "area" || color == "displacement") {
              VFSD_CHECK(deformed, "--color ", color, ": needs --deformed MESH");
              const Quantity q = color == "distortion" ? Quantity::Distortion
                                 : color == "area"     ? Quantity::Area
                                                       : Quantity::Displacement;
              const std::vector<double> values = vertex_quantity(rest, shown, q);
              double lo = 0, hi = 1;
              if (!opt->range.empty()) {
                lo = opt->range[0], hi = opt->range[1];
              } else if (q == Quantity::Distortion) {  // robust range: the 98th percentile (outliers saturate)
                lo = 1.0;
                hi = std::max(percentile(values, 0.98), lo + 0.01);
              } else if (q == Quantity::Area) {
                std::vector<double> dev;
                for (double v : values) dev.push_back(std::fabs(v - 1.0));
                const double m = std::max(percentile(dev, 0.98), 0.01);
                lo = 1.0 - m, hi = 1.0 + m;
              } else {
                hi = std::max(percentile(values, 0.99), lo + 1e-9);
              }
              const ColorMap map = !opt->colormap.empty()         ? parse_colormap(opt->colormap)
                                   : q == Quantity::Area          ? ColorMap::Diverging
                                   : q == Quantity::Distortion    ? ColorMap::Viridis
                                                                  : ColorMap::Viridis;
              scene.vertex_colors = apply_colormap(map, values, lo, hi);
              const char* label = q == Quantity::Distortion ? "S1/S2" : q == Quantity::Area ? "A'/A" : "|DX|";
              scene.colorbar = ColorBar{map, lo, hi, label};
            } else {
              VFSD_CHECK(color == "none", "--color '", color, "' (valid: labels, distortion, area, displacement, none)");
            }

            if (problem && !opt->no_boundaries) {
              const RigidMotion motion = deformed ? problem->motion.scaled(opt->amount) : RigidMotion::identity();
              const auto& b = problem->boundaries;
              const double r_in = opt->tube_radius > 0 ? opt->tube_radius : std::max(b.params.t_inner, 0.004 * diag);
              const double r_out = opt->tube_radius > 0 ? opt->tube_radius : std::max(b.params.t_outer, 0.004 * diag);
              Tube inner{{}, true, r_in, kInnerBoundaryColor};
              for (const auto& p : b.inner.points()) inner.points.push_back(motion.apply(p));
              scene.tubes.push_back(inner);
              scene.tubes.push_back(Tube{b.outer.points(), true, r_out, kOuterBoundaryColor});
              if (opt->control_points) {
                for (const auto& p : inner.points) scene.spheres.push_back(Sphere{p, 1.7 * r_in, Rgb{0.45f, 0.02f, 0.02f}, false});
                for (const auto& p : b.outer.points()) scene.spheres.push_back(Sphere{p, 1.7 * r_out, Rgb{0.02f, 0.05f, 0.4f}, false});
              }
              // The knob: a stick along the rest normal at the knob vertex; the joint: a sphere.
              const Positions N = vertex_normals(rest.V, rest.F);
              const int kv = problem->regions.knob_vertex;
              const Eigen::Vector3d n = kv >= 0 ? Eigen::Vector3d(N.row(kv).transpose()) : Eigen::Vector3d::UnitZ();
              const Eigen::Vector3d k0 = scenario->knob;
              scene.sticks.push_back(Stick{motion.apply(k0), motion.apply(k0 + 0.12 * diag * n), 0.006 * diag, kKnobColor});
              if (scenario->joint)
                scene.spheres.push_back(Sphere{*scenario->joint, 0.014 * diag, kJointColor, true});
            }
            if (problem && opt->mark_bands) {
              const double r = std::max(0.25 * mean_edge_length(rest.V, rest.F), 0.002 * diag);
              for (int v = 0; v < rest.num_vertices(); ++v) {
                const Region reg = problem->regions.labels[v];
                if (reg == Region::InnerBand || reg == Region::OuterBand)
                  scene.spheres.push_back(Sphere{shown.row(v).transpose(), r, Rgb{0.05f, 0.05f, 0.05f}, false});
              }
            }

            // Camera.
            const double aspect = static_cast<double>(opt->width) / opt->height;
            if (!opt->eye.empty()) {
              scene.camera.eye = vec3(opt->eye, "--eye");
              scene.camera.target = vec3(opt->target, "--target");
              scene.camera.up = opt->up.empty() ? Eigen::Vector3d::UnitY() : vec3(opt->up, "--up");
              scene.camera.fov_y_deg = opt->fov;
            } else {
              Positions fit_points;
              const std::string fit = opt->fit == "auto" ? (deformed ? "both" : "shown") : opt->fit;
              if (!opt->fit_mesh.empty()) {
                fit_points = read_mesh(opt->fit_mesh).V;
              } else if (fit == "moving") {
                VFSD_CHECK(problem, "--fit moving: needs a scenario");
                std::vector<int> ids;
                for (int v = 0; v < rest.num_vertices(); ++v)
                  if (problem->regions.labels[v] != Region::Fixed) ids.push_back(v);
                fit_points.resize(static_cast<Eigen::Index>(2 * ids.size()), 3);
                for (std::size_t i = 0; i < ids.size(); ++i) {
                  fit_points.row(static_cast<Eigen::Index>(2 * i)) = rest.V.row(ids[i]);
                  fit_points.row(static_cast<Eigen::Index>(2 * i + 1)) = shown.row(ids[i]);
                }
              } else if (fit == "rest") {
                fit_points = rest.V;
              } else if (fit == "shown") {
                fit_points = shown;
              } else {
                fit_points.resize(rest.V.rows() + shown.rows(), 3);
                fit_points << rest.V, shown;
              }
              // Overlays count too (the knob sticks out of the mesh).
              std::vector<Eigen::Vector3d> extra;
              for (const Tube& t : scene.tubes) extra.insert(extra.end(), t.points.begin(), t.points.end());
              for (const Stick& k : scene.sticks) extra.push_back(k.b);
              if (!extra.empty()) {
                const Eigen::Index n0 = fit_points.rows();
                fit_points.conservativeResize(n0 + static_cast<Eigen::Index>(extra.size()), 3);
                for (std::size_t i = 0; i < extra.size(); ++i) fit_points.row(n0 + static_cast<Eigen::Index>(i)) = extra[i].transpose();
              }
              const auto [centre, radius] = bounding_sphere(fit_points);
              CameraFit cf;
              if (!opt->view.empty()) cf.view = vec3(opt->view, "--view");
              if (!opt->up.empty()) cf.up = vec3(opt->up, "--up");
              cf.zoom = opt->zoom;
              cf.fov_y_deg = opt->fov;
              scene.camera = fit_camera(centre, radius, cf, aspect);
            }
            RenderSettings rs;
            rs.width = opt->width;
            rs.height = opt->height;
            rs.samples = opt->samples;
            const Image image = engine->render(scene, rs);
            write_png(opt->output, image);
            if (!opt->quiet)
              std::cout << "wrote " << opt->output << " (" << opt->width << "x" << opt->height << ", "
                        << engine->description() << ")\n";
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
