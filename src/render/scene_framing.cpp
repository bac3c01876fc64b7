#include "render/scene_framing.h"

#include <array>
#include <vector>

#include "core/errors.h"

namespace vfsd::render {

namespace {

constexpr std::array<FitTo, 5> kFits = {FitTo::Auto, FitTo::Rest, FitTo::Shown, FitTo::Both, FitTo::Moving};

/// Rest and shown positions of the vertices outside the fixed region, interleaved.
Positions moving_points(const SceneInput& input) {
  VFSD_CHECK(input.scenario, "--fit moving: needs a scenario");
  const Positions& rest = input.rest.V;
  const Positions& shown = input.shown();
  const std::vector<Region>& labels = input.scenario->problem->regions.labels;
  std::vector<int> ids;
  for (int v = 0; v < input.rest.num_vertices(); ++v)
    if (labels[v] != Region::Fixed) ids.push_back(v);
  Positions P(static_cast<Eigen::Index>(2 * ids.size()), 3);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    P.row(static_cast<Eigen::Index>(2 * i)) = rest.row(ids[i]);
    P.row(static_cast<Eigen::Index>(2 * i + 1)) = shown.row(ids[i]);
  }
  return P;
}

/// The mesh points the camera fits, as `settings` choose them.
Positions mesh_fit_points(const SceneInput& input, const FramingSettings& settings) {
  if (settings.fit_points) return *settings.fit_points;
  const FitTo fit = settings.fit != FitTo::Auto ? settings.fit : input.deformed ? FitTo::Both : FitTo::Shown;
  switch (fit) {
    case FitTo::Moving: return moving_points(input);
    case FitTo::Rest: return input.rest.V;
    case FitTo::Shown: return input.shown();
    case FitTo::Auto:
    case FitTo::Both: break;
  }
  Positions P(input.rest.V.rows() + input.shown().rows(), 3);
  P << input.rest.V, input.shown();
  return P;
}

/// Appends the tube points and the knob tips of `scene` to `P`.
void append_overlay_points(const Scene& scene, Positions& P) {
  std::vector<Eigen::Vector3d> extra;
  for (const Tube& t : scene.tubes) extra.insert(extra.end(), t.points.begin(), t.points.end());
  for (const Stick& k : scene.sticks) extra.push_back(k.b);
  if (extra.empty()) return;
  const Eigen::Index n0 = P.rows();
  P.conservativeResize(n0 + static_cast<Eigen::Index>(extra.size()), 3);
  for (std::size_t i = 0; i < extra.size(); ++i) P.row(n0 + static_cast<Eigen::Index>(i)) = extra[i].transpose();
}

}  // namespace

const char* fit_to_name(FitTo fit) {
  switch (fit) {
    case FitTo::Auto: return "auto";
    case FitTo::Rest: return "rest";
    case FitTo::Shown: return "shown";
    case FitTo::Both: return "both";
    case FitTo::Moving: return "moving";
  }
  return "?";
}

FitTo parse_fit_to(const std::string& name) {
  for (FitTo fit : kFits)
    if (name == fit_to_name(fit)) return fit;
  VFSD_THROW(InvalidInput, "--fit: '", name, "' (valid: auto, rest, shown, both, moving)");
}

Camera frame_camera(const Scene& scene, const SceneInput& input, const FramingSettings& settings) {
  VFSD_CHECK(settings.eye.has_value() == settings.target.has_value(), "--eye and --target go together");
  if (settings.eye) {
    Camera c;
    c.eye = *settings.eye;
    c.target = *settings.target;
    c.up = settings.camera.up;
    c.fov_y_deg = settings.camera.fov_y_deg;
    return c;
  }
  Positions P = mesh_fit_points(input, settings);
  append_overlay_points(scene, P);  // the knob sticks out of the mesh
  const auto [centre, radius] = bounding_sphere(P);
  return fit_camera(centre, radius, settings.camera, settings.aspect);
}

}  // namespace vfsd::render
