#pragma once
/// \file problem_field.h
/// The VFSD velocity field of a problem at an amount λ: the blended field of the scaled motion, or the
/// quadratic twist field when the problem asks for it. One construction shared by the CPU and GLSL
/// deformers, the space map of the field distortion and the RK4 reference error, so all integrate the
/// same field.

#include "deform/problem.h"
#include "field/deformation_field.h"
#include "field/motion_fields.h"
#include "field/rigid_motion.h"

namespace vfsd {

/// The scalar pair (e, f) for `problem` under the handle motion `motion` (not the identity): the field of
/// the motion, or the quadratic twist normalised at the axial coordinate s_h of the inner polygon's
/// barycentre (docs/method.md §4d), so the handle turns by exactly the motion's angle.
MotionField make_motion_field(const Problem& problem, const RigidMotion& motion);

/// v(x, t) for `problem` under the handle motion `motion` (not the identity).
DeformationField make_vfsd_field(const Problem& problem, const RigidMotion& motion);

/// v(x, t) for `problem` under amount λ (problem.motion scaled by λ; the caller handles the identity).
DeformationField make_vfsd_field(const Problem& problem, double amount);

}  // namespace vfsd
