#pragma once
/// \file vfsd_space_map.h
/// The space deformation φ of the VFSD method for a problem and an amount λ: any point integrated
/// along its path line through the same time-dependent field and with the same integrator settings
/// (DOPRI5 or RK4) the CPU deformer uses for support vertices. This is what field distortion
/// samples for VFSD (it is a space deformation, no extension needed).

#include "deform/problem.h"
#include "metrics/field_distortion.h"

namespace vfsd {

/// φ_λ for `problem` (copied into the closure; the map outlives the problem). The identity for an
/// identity motion. Thread-safe. The returned map throws SolverFailure where a path line cannot be
/// integrated (field too steep, e.g. a point between nearly touching tubes).
/// \throw InvalidInput for a non-finite amount.
SpaceMap make_vfsd_space_map(const Problem& problem, double amount);

}  // namespace vfsd
