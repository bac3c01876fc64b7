#pragma once
/// \file region_checks.h
/// Checks of the shared boundary conditions (docs/design.md): H ∪ I must move rigidly, O ∪ Fx must stay.

#include <Eigen/Geometry>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

/// Best rigid motion (Kabsch, proper rotation, no scale) taking rest.row(i) to deformed.row(i) for
/// i in `vertices`, in the least-squares sense. \pre at least one vertex; indices valid.
Eigen::Isometry3d best_rigid_fit(const Positions& rest, const Positions& deformed, const std::vector<int>& vertices);

/// max_i |T(rest_i) − deformed_i| over `vertices` for the best rigid fit T, divided by `scale`
/// (the rest bounding-box diagonal). 0 for an exactly rigid motion. \pre vertices non-empty, scale > 0.
double rigidity_error(const Positions& rest, const Positions& deformed, const std::vector<int>& vertices, double scale);

/// max_i |deformed_i − rest_i| over `vertices` divided by `scale`; 0 for an empty list.
double max_displacement(const Positions& rest, const Positions& deformed, const std::vector<int>& vertices, double scale);

}  // namespace vfsd
