// vfsd render MESH_OR_SCENARIO [--deformed MESH] [--color auto|labels|distortion|area|displacement|none]
//             [--width W --height H] [--view x,y,z] [--up x,y,z] [--zoom f] [--no-boundaries] -o IMG.png
// Renders a mesh, or a scenario's mesh with its implicit boundaries as tubes, the knob as a stick and
// the joint as a sphere, coloured by region or by a per-vertex heat map (with a colour bar), into a
// PNG (written atomically). With --deformed the deformed mesh is drawn with colours computed on the
// rest mesh, and the inner tube and the knob are moved by the scenario's motion (amount --amount).
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/errors.h"
#include "mesh/io.h"
#include "render/engine.h"
#include "render/scene_builder.h"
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
  std::string rest_mesh;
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

std::optional<Eigen::Vector3d> optional_vec3(const std::vector<double>& v, const char* option) {
  if (v.empty()) return std::nullopt;
  return vec3(v, option);
}

bool is_scenario(const std::string& path) {
  return std::filesystem::path(path).extension() == ".json";
}

void add_render_options(CLI::App* app, RenderOptions& opt) {
  app->add_option("input", opt.input, "mesh file (.off .ply .obj .stl), builtin:NAME?.. spec, or scenario .json")
      ->required();
  app->add_option("--deformed,-d", opt.deformed, "deformed mesh (same vertices as the rest mesh) to draw instead");
  app->add_option("--rest-mesh", opt.rest_mesh,
                  "scenario input: this rest mesh instead of the scenario's (e.g. vfsd-refined's refined rest mesh, "
                  "which vfsd compare writes as METHOD_rest.off), regions computed on it");
  app->add_option("--color,-c", opt.color,
                  "auto (labels for a scenario, none for a mesh; the default), labels (regions; scenario only), "
                  "distortion (conformal sigma1/sigma2), area (A'/A), displacement, none");
  app->add_option("--colormap", opt.colormap, "viridis, diverging, heat (default: by --color)");
  app->add_option("--range", opt.range, "heat-map range lo,hi (default: the data's)")->delimiter(',');
  app->add_option("--width,-W", opt.width, "image width in pixels")->capture_default_str();
  app->add_option("--height,-H", opt.height, "image height in pixels")->capture_default_str();
  app->add_option("--samples", opt.samples, "MSAA samples (1 = none)")->capture_default_str();
  app->add_option("--view", opt.view, "view direction x,y,z (from the eye towards the object)")->delimiter(',');
  app->add_option("--up", opt.up, "up vector x,y,z")->delimiter(',');
  app->add_option("--zoom", opt.zoom, "zoom factor (> 1 closer)")->capture_default_str();
  app->add_option("--fov", opt.fov, "vertical field of view in degrees")->capture_default_str();
  app->add_option("--eye", opt.eye, "explicit camera position x,y,z (with --target)")->delimiter(',');
  app->add_option("--target", opt.target, "explicit camera target x,y,z (with --eye)")->delimiter(',');
  app->add_option("--fit", opt.fit,
                  "fit the camera to: auto (both with --deformed, else shown), rest, shown, both (rest and shown), "
                  "moving (the non-fixed regions, rest and shown)")
      ->capture_default_str();
  app->add_option("--fit-mesh", opt.fit_mesh, "fit the camera to this mesh instead (same camera across images)");
  app->add_flag("--no-boundaries", opt.no_boundaries, "do not draw the boundary tubes, the knob and the joint");
  app->add_flag("--control-points", opt.control_points, "mark the boundaries' control points with balls");
  app->add_flag("--mark-bands", opt.mark_bands, "mark the vertices inside the boundary tubes with dots");
  app->add_option("--tube-radius", opt.tube_radius,
                  "tube radius in mesh units (default: max(t, 0.4% of the diagonal))");
  app->add_option("--amount,-a", opt.amount, "amount of the motion applied to the inner tube and knob with --deformed")
      ->capture_default_str();
  app->add_option("--title", opt.title, "text at the top left");
  app->add_option("--caption", opt.caption, "text at the bottom");
  app->add_option("--engine", opt.engine, "render engine: auto, gl, osmesa, egl, null")->capture_default_str();
  app->add_option("--output,-o", opt.output, "output PNG, written atomically")->required();
  app->add_flag("--quiet,-q", opt.quiet, "print nothing on success");
}

/// The scene settings the options ask for, each value checked here, before anything is loaded
/// (build_scene checks what depends on the input, and --eye without --target); --fit-mesh is loaded
/// with the input.
render::SceneSettings scene_settings(const RenderOptions& o) {
  using namespace render;
  VFSD_CHECK(o.range.empty() || (o.range.size() == 2 && o.range[1] > o.range[0]),
             "--range: expected lo,hi with lo < hi");
  SceneSettings s;
  if (!o.color.empty()) s.coloring.by = parse_color_by(o.color);
  if (!o.colormap.empty()) s.coloring.colormap = parse_colormap(o.colormap);
  if (!o.range.empty()) s.coloring.range = HeatRange{o.range[0], o.range[1]};
  s.overlays = OverlaySettings{!o.no_boundaries, o.control_points, o.mark_bands, o.tube_radius, o.amount};
  s.framing.fit = parse_fit_to(o.fit);
  if (auto view = optional_vec3(o.view, "--view")) s.framing.camera.view = *view;
  if (auto up = optional_vec3(o.up, "--up")) s.framing.camera.up = *up;
  s.framing.camera.zoom = o.zoom;
  s.framing.camera.fov_y_deg = o.fov;
  s.framing.eye = optional_vec3(o.eye, "--eye");
  s.framing.target = optional_vec3(o.target, "--target");
  s.framing.aspect = static_cast<double>(o.width) / o.height;
  s.title = o.title;
  s.caption = o.caption;
  return s;
}

/// The input mesh or scenario, and --deformed.
render::SceneInput load_scene_input(const RenderOptions& o) {
  render::SceneInput in;
  if (is_scenario(o.input)) {
    Scenario scenario = load_scenario(o.input);
    if (!o.rest_mesh.empty()) scenario.mesh = o.rest_mesh;
    auto problem = build_problem(scenario);
    in.rest = problem->rest;
    in.scenario = render::SceneScenario{std::move(problem), scenario.knob, scenario.joint};
  } else {
    VFSD_CHECK(o.rest_mesh.empty(), "--rest-mesh: needs a scenario input, got '", o.input, "'");
    in.rest = load_mesh(o.input);
  }
  if (!o.deformed.empty()) {
    Mesh d = read_mesh(o.deformed);
    VFSD_CHECK(d.num_vertices() == in.rest.num_vertices(), "--deformed '", o.deformed, "': ", d.num_vertices(),
               " vertices, the rest mesh has ", in.rest.num_vertices());
    in.deformed = std::move(d.V);
  }
  return in;
}

int run_render(const RenderOptions& o) {
  using namespace render;
  VFSD_CHECK(std::filesystem::path(o.output).extension() == ".png", "--output '", o.output, "': must end in .png");
  VFSD_CHECK(o.width >= 16 && o.height >= 16 && o.width <= 8192 && o.height <= 8192,
             "--width/--height: must be in 16..8192, got ", o.width, "x", o.height);
  SceneSettings settings = scene_settings(o);
  // The engine first: an unknown name is bad usage, a missing GL context a failure with a message.
  std::unique_ptr<Engine> engine = make_engine(o.engine);
  const SceneInput input = load_scene_input(o);
  if (!o.fit_mesh.empty()) settings.framing.fit_points = read_mesh(o.fit_mesh).V;
  const Scene scene = build_scene(input, settings);
  const Image image = engine->render(scene, RenderSettings{o.width, o.height, o.samples});
  write_png(o.output, image);
  if (!o.quiet)
    std::cout << "wrote " << o.output << " (" << o.width << "x" << o.height << ", " << engine->description()
              << ")\n";
  return static_cast<int>(kOk);
}

}  // namespace

Command add_render_command(CLI::App& root) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* app =
      root.add_subcommand("render", "Render a mesh or a scenario (boundaries, knob, joint, regions, heat maps) to PNG");
  add_render_options(app, *opt);
  return {app, [opt] { return run_render(*opt); }};
}

}  // namespace vfsd::app
