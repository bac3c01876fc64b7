#pragma once
/// \file lane_driver.h
/// The lane driver: DOPRI5 over many path lines at once; kLanes path lines advance in lock step through the
/// FieldKernel, each with its own time, step size and accept/reject decision (the same tableau,
/// error norm and controller as integrate_dopri5); a lane whose path line reaches t = 1 is refilled
/// with the next one. A path line's result depends only on its own start point, so it is the same for
/// any batch composition and thread count.

#include <vector>

#include "deform/integrator.h"
#include "field/field_kernel.h"
#include "mesh/mesh.h"

namespace vfsd {

/// Integrates the rows `vertices[begin..end)` of `rest` from t = 0 to 1 and writes the end points into
/// the same rows of `out`; per-vertex statistics go to stats[i] and the band check at t = 1
/// (δ_i ≤ 0 or δ_o ≤ 0) to violation[i], indexed like `vertices`.
/// \throw IntegrationFailure as integrate_dopri5, with path_line_failure's message naming the vertex
///        (step below h_min, too many steps, non-finite state).
void integrate_path_lines(const FieldKernel& kernel, const IntegratorSettings& settings, const Positions& rest,
                          const std::vector<int>& vertices, int begin, int end, Positions& out,
                          std::vector<PathStats>& stats, std::vector<unsigned char>& violation);

}  // namespace vfsd
