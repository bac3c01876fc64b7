#pragma once
/// \file integrator.h
/// Path-line integrators for dx/dt = v(x, t): adaptive Dormand–Prince 5(4) per path line (docs/method.md §4h)
/// and fixed-step classic RK4 (the test oracle). Templates on the field callable so the inner loop
/// inlines; every RK stage is evaluated at its own stage time (the inner tube moves with t).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "deform/dopri5_tableau.h"

namespace vfsd {

enum class Integrator { Dopri5, Rk4 };

/// Integrator settings. Times are in the normalised motion time t ∈ [0,1].
struct IntegratorSettings {
  Integrator method = Integrator::Dopri5;
  double atol = 1e-7;         ///< DOPRI5 absolute tolerance, in mesh units (scenario tolerance × bbox diagonal)
  int rk4_steps = 50;         ///< RK4: number of equal steps over [t0, t1]
  double h_initial = 0.1;     ///< DOPRI5 first step
  double h_max = 0.25;        ///< DOPRI5 largest step
  double h_min = 1e-6;        ///< DOPRI5: below this step the integration fails loudly
  int max_steps = 10000;      ///< DOPRI5: accepted + rejected steps before failing

  /// \throw InvalidInput naming the field for non-positive or non-finite values.
  void validate() const;
};

/// Per-path-line counters.
struct PathStats {
  int accepted = 0;
  int rejected = 0;
  int evaluations = 0;
};

/// Classic RK4 with `steps` equal steps from t0 to t1, for any fixed-size state (position, or a
/// position with its variational matrix, see vfsd_space_map.cpp).
template <class Field, class State>
State integrate_rk4_state(const Field& v, State x, double t0, double t1, int steps, PathStats* stats = nullptr) {
  const double h = (t1 - t0) / steps;
  for (int i = 0; i < steps; ++i) {
    const double t = t0 + i * h;
    const State k1 = v(x, t);
    const State k2 = v(State(x + 0.5 * h * k1), t + 0.5 * h);
    const State k3 = v(State(x + 0.5 * h * k2), t + 0.5 * h);
    const State k4 = v(State(x + h * k3), t + h);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  if (stats) {
    stats->accepted += steps;
    stats->evaluations += 4 * steps;
  }
  return x;
}

/// RK4 for a path line dx/dt = v(x, t).
template <class Field>
Eigen::Vector3d integrate_rk4(const Field& v, const Eigen::Vector3d& x, double t0, double t1, int steps,
                              PathStats* stats = nullptr) {
  return integrate_rk4_state<Field, Eigen::Vector3d>(v, x, t0, t1, steps, stats);
}

/// Thrown by every DOPRI5 driver (scalar, lane driver, GLSL decoding) with path_line_failure's message.
class IntegrationFailure : public SolverFailure {
 public:
  using SolverFailure::SolverFailure;
};

/// The ways a DOPRI5 path line fails, the same for the scalar integrator, the lane driver and the GLSL shader.
enum class PathLineFailure {
  NonFinite,      ///< the state or its error estimate is NaN or infinite
  StepBelowHmin,  ///< a rejected step shrank below h_min
  TooManySteps,   ///< accepted + rejected steps exceeded max_steps
};

/// Where and how a path line failed.
struct PathLineFailurePoint {
  double t = 0.0;      ///< time of the failing step's start (the path line is stuck there)
  int vertex = -1;     ///< the path line's vertex; −1 when unknown (omitted from the message)
  double step = 0.0;   ///< StepBelowHmin: the shrunk step
  double t_end = 1.0;  ///< the end of the integration interval
};

/// The one wording of a path-line failure (every integrator throws it, so the backends' messages agree
/// word for word): names the vertex, the time and the settings that ran out (h_min, max_steps, atol).
std::string path_line_failure(PathLineFailure kind, const PathLineFailurePoint& at, const IntegratorSettings& s);

/// Dormand–Prince 5(4) with FSAL, max-norm error against `atol`, the predictive step-size controller of
/// dopri5_tableau.h (next_step_factor), last step clipped to end exactly at t1 (t1 > t0). Any
/// fixed-size state: every component is held to `atol` (scale components to the same units).
/// \param vertex named in the failure message (path_line_failure); −1: none.
/// \throw IntegrationFailure with path_line_failure's message.
template <class Field, class State>
State integrate_dopri5_state(const Field& v, State x, double t0, double t1, const IntegratorSettings& s,
                             PathStats* stats = nullptr, int vertex = -1) {
  using namespace dopri5;
  PathStats local;
  double t = t0;
  double h = std::min(s.h_initial, s.h_max);
  State k1 = v(x, t);
  local.evaluations = 1;
  StepHistory history;
  const double span = t1 - t0;
  while (t < t1) {
    bool last = false;
    if (t + h >= t1 - 1e-14 * span) {
      h = t1 - t;
      last = true;
    }
    const State k2 = v(State(x + h * (a21 * k1)), t + c2 * h);
    const State k3 = v(State(x + h * (a31 * k1 + a32 * k2)), t + c3 * h);
    const State k4 = v(State(x + h * (a41 * k1 + a42 * k2 + a43 * k3)), t + c4 * h);
    const State k5 = v(State(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)), t + c5 * h);
    const State k6 =
        v(State(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)), t + h);
    const State x_new = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const State k7 = v(x_new, t + h);
    local.evaluations += 6;
    const State err_vec = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    const double err = err_vec.cwiseAbs().maxCoeff() / s.atol;
    if (!std::isfinite(err) || !x_new.allFinite())
      throw IntegrationFailure(path_line_failure(PathLineFailure::NonFinite, {t, vertex, 0.0, t1}, s));
    const bool accepted = err <= 1.0;
    const double y = inv_fifth_root(err);
    const double factor = next_step_factor(accepted, y, h, history.h_acc, history.y_acc, history.cap);
    record_step(accepted, h, y, history.h_acc, history.y_acc, history.cap);
    if (accepted) {
      t = last ? t1 : t + h;
      x = x_new;
      k1 = k7;  // FSAL
      ++local.accepted;
      h = std::min(h * factor, s.h_max);
    } else {
      ++local.rejected;
      h *= factor;
      if (h < s.h_min)
        throw IntegrationFailure(path_line_failure(PathLineFailure::StepBelowHmin, {t, vertex, h, t1}, s));
    }
    if (local.accepted + local.rejected > s.max_steps)
      throw IntegrationFailure(path_line_failure(PathLineFailure::TooManySteps, {t, vertex, 0.0, t1}, s));
  }
  if (stats) {
    stats->accepted += local.accepted;
    stats->rejected += local.rejected;
    stats->evaluations += local.evaluations;
  }
  return x;
}

/// DOPRI5 for a path line dx/dt = v(x, t).
template <class Field>
Eigen::Vector3d integrate_dopri5(const Field& v, const Eigen::Vector3d& x, double t0, double t1,
                                 const IntegratorSettings& s, PathStats* stats = nullptr, int vertex = -1) {
  return integrate_dopri5_state<Field, Eigen::Vector3d>(v, x, t0, t1, s, stats, vertex);
}

}  // namespace vfsd
