#pragma once
/// \file scene_framing.h
/// The camera of a scene: explicit (eye and target), or fitted to a bounding sphere of chosen points
/// (the rest mesh, the shown one, both, only the moving regions, or another mesh so several images
/// share one camera) plus the overlays, since the knob sticks out of the mesh.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "render/scene.h"
#include "render/scene_input.h"

namespace vfsd::render {

/// Which points the fitted camera shows.
enum class FitTo {
  Auto,    ///< Both with a deformed mesh, else Shown
  Rest,    ///< the rest mesh
  Shown,   ///< the positions drawn
  Both,    ///< rest and shown (rest and deformed images of one scene then fit alike)
  Moving,  ///< the non-fixed vertices, rest and shown (needs a scenario): a close-up of the deformation
};

/// "auto", "rest", "shown", "both", "moving".
const char* fit_to_name(FitTo fit);
/// \throw InvalidInput naming `name` and listing the valid names.
FitTo parse_fit_to(const std::string& name);

struct FramingSettings {
  FitTo fit = FitTo::Auto;
  std::optional<Positions> fit_points;  ///< fit to these instead of `fit` (e.g. one mesh for several images)
  CameraFit camera;                     ///< view direction, up, zoom and field of view of the fitted camera
  /// An explicit camera (both or neither): looks from `eye` at `target` with camera.up and camera.fov_y_deg.
  std::optional<Eigen::Vector3d> eye, target;
  double aspect = 4.0 / 3.0;  ///< image width / height
};

/// The camera of `scene` (whose overlays are already added).
/// \throw InvalidInput for eye without target (or the reverse), Moving without a scenario, and from fit_camera.
Camera frame_camera(const Scene& scene, const SceneInput& input, const FramingSettings& settings);

}  // namespace vfsd::render
