#include "render/scene_overlays.h"

#include <algorithm>

namespace vfsd::render {

namespace {

// Darker shades of the tube colours, so control points stand out on their tube.
constexpr Rgb kInnerControlPointColor{0.45f, 0.02f, 0.02f};
constexpr Rgb kOuterControlPointColor{0.02f, 0.05f, 0.4f};
constexpr Rgb kBandMarkColor{0.05f, 0.05f, 0.05f};

/// The motion of the inner tube and the knob: none unless the deformed mesh is shown.
RigidMotion overlay_motion(const SceneInput& input, const OverlaySettings& settings) {
  return input.deformed ? input.scenario->problem->motion.scaled(settings.amount) : RigidMotion::identity();
}

void add_tubes(Scene& scene, const SceneInput& input, const OverlaySettings& settings, double diag) {
  const Boundaries& b = input.scenario->problem->boundaries;
  const RigidMotion motion = overlay_motion(input, settings);
  const double r_in = settings.tube_radius > 0 ? settings.tube_radius : std::max(b.params.t_inner, 0.004 * diag);
  const double r_out = settings.tube_radius > 0 ? settings.tube_radius : std::max(b.params.t_outer, 0.004 * diag);
  Tube inner{{}, true, r_in, kInnerBoundaryColor};
  for (const auto& p : b.inner.points()) inner.points.push_back(motion.apply(p));
  scene.tubes.push_back(inner);
  scene.tubes.push_back(Tube{b.outer.points(), true, r_out, kOuterBoundaryColor});
  if (!settings.control_points) return;
  for (const auto& p : inner.points) scene.spheres.push_back(Sphere{p, 1.7 * r_in, kInnerControlPointColor, false});
  for (const auto& p : b.outer.points())
    scene.spheres.push_back(Sphere{p, 1.7 * r_out, kOuterControlPointColor, false});
}

/// The knob: a stick of 12% of the diagonal along the rest normal at the knob vertex; the joint: a sphere.
void add_knob_and_joint(Scene& scene, const SceneInput& input, const OverlaySettings& settings, double diag) {
  const SceneScenario& s = *input.scenario;
  const RigidMotion motion = overlay_motion(input, settings);
  const Positions N = vertex_normals(input.rest.V, input.rest.F);
  const int kv = s.problem->regions.knob_vertex;
  const Eigen::Vector3d n = kv >= 0 ? Eigen::Vector3d(N.row(kv).transpose()) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d k0 = s.knob;
  scene.sticks.push_back(Stick{motion.apply(k0), motion.apply(k0 + 0.12 * diag * n), 0.006 * diag, kKnobColor});
  if (s.joint) scene.spheres.push_back(Sphere{*s.joint, 0.014 * diag, kJointColor, true});
}

/// Dots of a quarter edge length (at least 0.2% of the diagonal) on the band vertices, where shown.
void add_band_marks(Scene& scene, const SceneInput& input, double diag) {
  const Mesh& rest = input.rest;
  const Positions& shown = input.shown();
  const double r = std::max(0.25 * mean_edge_length(rest.V, rest.F), 0.002 * diag);
  const std::vector<Region>& labels = input.scenario->problem->regions.labels;
  for (int v = 0; v < rest.num_vertices(); ++v)
    if (labels[v] == Region::InnerBand || labels[v] == Region::OuterBand)
      scene.spheres.push_back(Sphere{shown.row(v).transpose(), r, kBandMarkColor, false});
}

}  // namespace

void add_overlays(Scene& scene, const SceneInput& input, const OverlaySettings& settings) {
  if (!input.scenario) return;
  const double diag = bounding_box_diagonal(input.rest.V);
  if (settings.boundaries) {
    add_tubes(scene, input, settings, diag);
    add_knob_and_joint(scene, input, settings, diag);
  }
  if (settings.mark_bands) add_band_marks(scene, input, diag);
}

}  // namespace vfsd::render
