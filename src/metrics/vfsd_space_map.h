#pragma once
/// \file vfsd_space_map.h
/// The space deformation φ of the VFSD method for a problem and an amount λ: any point integrated
/// along its path line through the same time-dependent field and with the same integrator settings
/// (DOPRI5 or RK4) the CPU deformer uses for support vertices. This is what field distortion
/// samples for VFSD (it is a space deformation, no extension needed).

#include "deform/problem.h"
#include "metrics/field_distortion.h"

namespace vfsd {

/// φ_λ for `problem` (copied into the closure; the map outlives the problem): the flow of the
/// blended divergence-free field over all of space, so det F = 1 up to the integrator and the finite
/// differences. It equals the deformer's result on support vertices to the integration tolerance (and to
/// rounding, 1e-12 on the test cylinder, with the double kernel, VfsdSettings::kernel = KernelPath::Double,
/// where no accept/reject decision flips) and on the inner band (b = 1 there); on the handle side away from the inner tube the blend b < 1, so there the flow
/// is not the closed-form T_λ the deformer applies to H. Where the polygon distance is not smooth
/// (e.g. the axis of a ring polygon, its medial axis) neither is the flow, and det F shows spikes.
/// With its Jacobian (SpaceMap::with_jacobian): the variational equation dF/dt = J_v F integrated with
/// the path line in one state (position and bbox-diagonal·F, one absolute tolerance), so det F = 1 up
/// to the integrator; the position it returns is within the tolerance of `map`'s, not bit-identical.
/// The identity for an identity motion. Thread-safe. The returned map throws SolverFailure where a path line cannot be
/// integrated (field too steep, e.g. a point between nearly touching tubes).
/// \throw InvalidInput for a non-finite amount.
SpaceMap make_vfsd_space_map(const Problem& problem, double amount);

}  // namespace vfsd
