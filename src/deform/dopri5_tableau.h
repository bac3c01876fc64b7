#pragma once
/// \file dopri5_tableau.h
/// The Dormand–Prince 5(4) Butcher tableau (Dormand & Prince 1980), shared by the scalar integrator
/// (integrator.h) and the lane-batched one (lane_driver.cpp), so both use the same tableau and
/// controller.

#include <bit>
#include <cstdint>

namespace vfsd::dopri5 {

constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
/// 5th-order weights (b2 = 0, b7 = 0; FSAL: the last stage is f at the new point).
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
/// e = b(5th) − b*(4th), the embedded error estimate.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;

/// err^(−1/5) for err clamped to [1.8e-4, 1900] (where the elementary factor's clamps saturate; the
/// predictive factor uses the same clamped value, which only makes it more cautious below 1.8e-4), without
/// pow: a bit-level first guess and five Newton steps on y⁵·err = 1 (within 2.2 ulp of std::pow over
/// 2 million samples of err in [1e-12, 1e8]). Branch-free, so lane loops vectorise (always_inline: a
/// call inside a lane loop would stop that).
__attribute__((always_inline)) inline double inv_fifth_root(double err) {
  const double e = err < 1.8e-4 ? 1.8e-4 : (err > 1900.0 ? 1900.0 : err);
  // bits(x^p) ≈ (1 − p)·bits(1) + p·bits(x) with p = −1/5 (the exponent field is a scaled log2).
  constexpr double one_bits = 4607182418800017408.0;  // bits of 1.0
  const double guess_bits = 1.2 * one_bits - 0.2 * static_cast<double>(std::bit_cast<std::int64_t>(e));
  double y = std::bit_cast<double>(static_cast<std::int64_t>(guess_bits));
  for (int i = 0; i < 5; ++i) {
    const double y2 = y * y;
    y = y * (1.2 - 0.2 * e * (y2 * y2 * y));
  }
  return y;
}

__attribute__((always_inline)) inline double clamp_factor(double f) { return f < 0.2 ? 0.2 : (f > 5.0 ? 5.0 : f); }

/// The step-size controller both integrators use (and the GLSL shader mirrors). With the elementary
/// factor clamp(0.9·err^(−1/5), 0.2, 5) (docs/method.md §4h's elementary controller): after a rejected step
/// h ← h·min(elementary, 1); after an accepted one h ← h·min(elementary, predictive, cap):
/// - predictive (Gustafsson 1994, as in Hairer & Wanner's RADAU5): 0.9·(h/h_acc)·(err_acc/err)^(1/5)
///   ·err^(−1/5), where h_acc, err_acc belong to the previous accepted step (err_acc ≥ 1e-2). Path lines
///   that run into a steeper part of the field need ever smaller steps; the elementary controller grows
///   the step after every success and so was rejected on every other step there (20 % of all steps
///   were rejections on the Table 1 leg 1 stand-in at tolerance 5e-8, 10 % with this controller);
/// - cap: 1 right after a rejection (Hairer's DOPRI5 rule), 5 otherwise.
/// From the same state it never takes a larger step than docs/method.md §4h's elementary controller.
/// Lane loops keep the history in arrays, hence the plain-number interface.
struct StepHistory {
  double h_acc = 0.0;  ///< previous accepted step (0: none yet)
  double y_acc = 1.0;  ///< err_acc^(−1/5) of that step
  double cap = 5.0;    ///< largest growth factor of the next accepted step
};

/// err_acc^(−1/5) with err_acc clamped to ≥ 1e-2, from y = err^(−1/5) (y decreases with err).
constexpr double kMaxAcceptedY = 2.5118864315095801;  // (1e-2)^(−1/5)

/// The factor of the next step after a step of size h with y = inv_fifth_root(err); `accepted` is err ≤ 1.
__attribute__((always_inline)) inline double next_step_factor(bool accepted, double y, double h, double h_acc,
                                                              double y_acc, double cap) {
  const double elementary = clamp_factor(0.9 * y);
  const double predictive = h_acc > 0.0 ? clamp_factor(0.9 * (h / h_acc) * (y * y / y_acc)) : 5.0;
  const double grown = elementary < predictive ? elementary : predictive;
  const double a = grown < cap ? grown : cap;
  return accepted ? a : (elementary < 1.0 ? elementary : 1.0);
}

/// Updates the history (StepHistory's fields) after a step (h, y = inv_fifth_root(err)). Branch-free,
/// so the lane driver's update loop vectorises.
__attribute__((always_inline)) inline void record_step(bool accepted, double h, double y, double& h_acc,
                                                       double& y_acc, double& cap) {
  h_acc = accepted ? h : h_acc;
  y_acc = accepted ? (y < kMaxAcceptedY ? y : kMaxAcceptedY) : y_acc;
  cap = accepted ? 5.0 : 1.0;
}

}  // namespace vfsd::dopri5
