#pragma once
/// \file reference_error.h
/// How far a VFSD result lies from the same flow integrated with many fixed RK4 steps: the accuracy gate
/// of issue 8 ("final positions within 1e-5 × bounding-box diagonal of an RK4 reference"), so a speed is
/// only quoted next to the accuracy it was measured at.

#include "deform/problem.h"

namespace vfsd {

struct ReferenceErrorSettings {
  /// Support vertices compared, evenly spread over the support; 0 (the default) compares all of them.
  /// Sampling is not safe for a gate: the exact segment distance makes v only Lipschitz across the
  /// end-cap planes of every segment, DOPRI5's error estimate misses the error of steps that cross
  /// them (320× for one step on leg 1), and the worst path lines are scattered. At tolerance 5e-8,
  /// 1000 samples reported 5.5e-6 on the dragon stand-in where all 49,118 support vertices give 1.35e-5.
  /// Each compared vertex costs 4·rk4_steps scalar field evaluations (about 60× the evaluations DOPRI5
  /// spends on it at the Table 1 tolerance), run in parallel.
  int samples = 0;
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
///        finite, samples is negative or rk4_steps is not positive.
ReferenceError vfsd_reference_error(const Problem& problem, double amount, const Positions& deformed,
                                    const ReferenceErrorSettings& settings = {});

}  // namespace vfsd
