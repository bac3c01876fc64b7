#pragma once
/// \file scene_input.h
/// What a scene is built from (render/scene_builder.h): the rest mesh, optionally a deformed copy that
/// is drawn instead, and optionally the scenario behind them. Colours, overlays and the camera are
/// derived from these and the settings; loading files is the caller's business.

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "deform/problem.h"
#include "mesh/mesh.h"

namespace vfsd::render {

/// The scenario part of a scene.
struct SceneScenario {
  std::shared_ptr<const Problem> problem;          ///< regions, boundaries and motion; never null
  Eigen::Vector3d knob = Eigen::Vector3d::Zero();  ///< the knob point (foot of the knob stick)
  std::optional<Eigen::Vector3d> joint;            ///< the rotation centre (a sphere), when the scenario has one
};

struct SceneInput {
  Mesh rest;                              ///< the rest mesh: faces, normals and quantities come from it
  std::optional<Positions> deformed;      ///< drawn instead of rest.V (same #V); enables heat maps
  std::optional<SceneScenario> scenario;  ///< enables region colours, boundary tubes, knob and joint

  /// The positions drawn: the deformed ones, else the rest ones.
  const Positions& shown() const { return deformed ? *deformed : rest.V; }
};

}  // namespace vfsd::render
