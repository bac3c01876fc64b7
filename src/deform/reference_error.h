#pragma once
/// \file reference_error.h
/// How far a VFSD result lies from the same flow integrated with many fixed RK4 steps: the accuracy gate
/// of issue 8 ("final positions within 1e-5 × bounding-box diagonal of an RK4 reference"), so a speed is
/// only quoted next to the accuracy it was measured at.

#include "deform/problem.h"

namespace vfsd {

struct ReferenceErrorSettings {
  /// Support vertices compared, evenly spread over the support (all if fewer). The worst path lines are
  /// rare: on the Table 1 stand-ins 200 samples missed errors that 2000 samples found (1.0e-5 against
  /// 1.2e-5 × diagonal on leg 1 at tolerance 1e-7), so the default is 1000.
  int samples = 1000;
  /// Fixed RK4 steps of the reference path lines (1000 and 8000 steps agree to 1e-8 × diagonal on leg 1).
  int rk4_steps = 1000;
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
