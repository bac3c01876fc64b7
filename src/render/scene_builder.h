#pragma once
/// \file scene_builder.h
/// From a mesh (and optionally a deformed copy and its scenario) to the Scene an engine draws: the
/// colours (render/scene_coloring.h), the overlays (render/scene_overlays.h) and the camera
/// (render/scene_framing.h), in that order since the camera fits the overlays too. `vfsd render`
/// parses its options into these settings; other callers (figures, tests) build scenes the same way.
/// Error messages name the `vfsd render` options the settings mirror.

#include <string>

#include "render/scene.h"
#include "render/scene_coloring.h"
#include "render/scene_framing.h"
#include "render/scene_input.h"
#include "render/scene_overlays.h"

namespace vfsd::render {

struct SceneSettings {
  ColoringSettings coloring;  ///< default: regions for a scenario, the plain surface for a mesh
  OverlaySettings overlays;   ///< default: tubes, knob and joint (scenario only)
  FramingSettings framing;    ///< default: fitted to the shown mesh (and the rest mesh when deformed)
  std::string title;          ///< drawn top-left; empty: none
  std::string caption;        ///< drawn bottom-centre; empty: none
};

/// The scene of `input` as `settings` say.
/// \throw InvalidInput when `input` is inconsistent (a deformed mesh or a scenario with another vertex
///        count than the rest mesh) or the settings ask for what the input lacks (see color_scene and
///        frame_camera).
Scene build_scene(const SceneInput& input, const SceneSettings& settings);

}  // namespace vfsd::render
