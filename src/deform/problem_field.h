#pragma once
/// \file problem_field.h
/// The VFSD velocity field of a problem at an amount λ: the blended field of the scaled motion, or the
/// quadratic twist field when the problem asks for it. One construction shared by the CPU deformer, the
/// space map of the field distortion and the RK4 reference error, so all integrate the same field.

#include "deform/problem.h"
#include "field/deformation_field.h"

namespace vfsd {

/// v(x, t) for `problem` under amount λ (problem.motion scaled by λ; the caller handles the identity).
DeformationField make_vfsd_field(const Problem& problem, double amount);

}  // namespace vfsd
