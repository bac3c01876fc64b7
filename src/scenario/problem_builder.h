#pragma once
/// \file problem_builder.h
/// Scenario → Problem: loads the mesh (file or builtin:), derives the motion from the knob/joint
/// controls, converts the relative tolerance to mesh units and classifies the regions.

#include <memory>

#include "deform/problem.h"
#include "scenario/scenario.h"

namespace vfsd {

/// Loads the scenario's rest mesh (load_mesh: a builtin: spec or a file).
Mesh load_scenario_mesh(const Scenario& scenario);

/// The rigid motion of the scenario (docs/method.md §4g): rotate (axis/angle or knob_to about the joint),
/// translate (offset or knob_to, centre = inner polygon's barycentre), twist (axis joint→knob).
RigidMotion scenario_motion(const Scenario& scenario);

/// Builds the full problem. \throw InvalidInput naming the scenario for every configuration error.
std::shared_ptr<Problem> build_problem(const Scenario& scenario);

/// Same, with an already loaded rest mesh (experiments reuse meshes across cells).
std::shared_ptr<Problem> build_problem(const Scenario& scenario, Mesh rest);

}  // namespace vfsd
