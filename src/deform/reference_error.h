#pragma once
/// \file reference_error.h
/// How far a VFSD result lies from the same flow integrated with many fixed RK4 steps: the accuracy gate
/// of issue 8 ("final positions within 1e-5 × bounding-box diagonal of an RK4 reference"), so a speed is
/// only quoted next to the accuracy it was measured at.

#include "deform/problem.h"

namespace vfsd {

struct ReferenceErrorSettings {
  int samples = 200;      ///< support vertices compared, evenly strided over the support (all if fewer)
  int rk4_steps = 2000;   ///< fixed RK4 steps of the reference path lines
};

struct ReferenceError {
  double max_relative = 0.0;  ///< max |x − x_RK4| over the samples, relative to the rest bbox diagonal
  int samples = 0;            ///< support vertices compared (0 when the support is empty)
  int rk4_steps = 0;
};

/// Compares `deformed` (a VFSD result of `problem` at `amount`) with RK4 path lines of the same field.
/// \throw InvalidInput when `deformed` does not have the rest mesh's vertex count, the amount is not
///        finite or the settings are not positive.
ReferenceError vfsd_reference_error(const Problem& problem, double amount, const Positions& deformed,
                                    const ReferenceErrorSettings& settings = {});

}  // namespace vfsd
