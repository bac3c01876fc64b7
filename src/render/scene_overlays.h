#pragma once
/// \file scene_overlays.h
/// The scenario drawn over the mesh: the two implicit boundaries as tubes (inner red, outer blue;
/// optionally balls on their control points), the knob as a yellow stick along the rest normal and
/// the joint as a white sphere drawn on top (it usually lies inside the shape), and optionally dots
/// on the band vertices (those inside the tubes). With a deformed mesh the inner tube and the knob
/// move with the scenario's motion scaled by `amount`; the joint and the outer tube stay.

#include "render/scene.h"
#include "render/scene_input.h"

namespace vfsd::render {

struct OverlaySettings {
  bool boundaries = true;       ///< the tubes, the knob and the joint
  bool control_points = false;  ///< balls (1.7 tube radii) on the boundaries' control points
  bool mark_bands = false;      ///< dots on the inner- and outer-band vertices
  /// Tube radius in mesh units; ≤ 0 picks max(t, 0.4% of the rest bounding-box diagonal) per tube, so
  /// a tube shows its threshold t but stays visible when t is tiny.
  double tube_radius = 0.0;
  double amount = 1.0;  ///< of the motion moving the inner tube and the knob (deformed input only)
};

/// Appends the overlays `settings` ask for to `scene`; nothing without a scenario.
void add_overlays(Scene& scene, const SceneInput& input, const OverlaySettings& settings);

}  // namespace vfsd::render
