#include "deform/lane_driver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "deform/dopri5_tableau.h"

// The lane loops below vectorise (AVX-512/AVX2 clones chosen at load time, as in field_kernel.cpp),
// the accept/reject update included; only the refill of finished lanes and the error checks are scalar.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define VFSD_DRIVER_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define VFSD_DRIVER_CLONES
#endif
#define VFSD_LANES _Pragma("omp simd") for (int l = 0; l < kLanes; ++l)

namespace vfsd {

namespace {
using namespace dopri5;

// The lanes' steps are helpers of the cloned integrate_path_lines; always inlined, so they are compiled for
// the clone's instruction set (one function, as before the split: results and vectorisation unchanged).
#define VFSD_LANE_INLINE __attribute__((always_inline)) inline

// Per-lane step history of the controller (StepHistory, as arrays the lane loops vectorise over).
struct LaneHistory {
  alignas(64) double h_acc[kLanes], y_acc[kLanes], cap[kLanes];
  void reset(int l) {
    const StepHistory fresh;
    h_acc[l] = fresh.h_acc, y_acc[l] = fresh.y_acc, cap[l] = fresh.cap;
  }
};

// x_s = x + h·Σ_j a_j k_j for the stage weights `a`.
template <int N>
VFSD_LANE_INLINE void combine(const LanePoints& x, const LaneArray& h, const double (&a)[N],
                              const LanePoints* const (&k)[N], LanePoints& xs) {
  VFSD_LANES {
    double dx = 0, dy = 0, dz = 0;
    for (int j = 0; j < N; ++j) {
      dx += a[j] * k[j]->x[l];
      dy += a[j] * k[j]->y[l];
      dz += a[j] * k[j]->z[l];
    }
    xs.x[l] = x.x[l] + h[l] * dx;
    xs.y[l] = x.y[l] + h[l] * dy;
    xs.z[l] = x.z[l] + h[l] * dz;
  }
}

// k1 = v(x₀, 0) of every path line of the range, in full batches up front: a lane refilled during the run
// then needs no evaluation of its own (a call for the one or two lanes refilled per step wasted the rest of
// its lanes, and came at almost every step). Three values per path line, indexed like vertices[begin..end).
std::vector<double> start_velocities(const FieldKernel& kernel, const Positions& rest, const std::vector<int>& vertices,
                                     int begin, int end) {
  std::vector<double> start_velocity(3 * static_cast<std::size_t>(std::max(0, end - begin)));
  for (int first = begin; first < end; first += kLanes) {
    LanePoints p, v;
    LaneArray t0;
    for (int l = 0; l < kLanes; ++l) {
      const int row = vertices[std::min(first + l, end - 1)];  // a short last batch repeats its last point
      p.x[l] = rest(row, 0), p.y[l] = rest(row, 1), p.z[l] = rest(row, 2);
      t0[l] = 0.0;
    }
    kernel.velocity(p, t0, v);
    for (int l = 0; l < kLanes && first + l < end; ++l) {
      double* k = &start_velocity[3 * static_cast<std::size_t>(first + l - begin)];
      k[0] = v.x[l], k[1] = v.y[l], k[2] = v.z[l];
    }
  }
  return start_velocity;
}

// kLanes path lines in lock step: the state of each lane and the steps of one DOPRI5 step for all of them.
// Idle lanes keep their last state and step h = 0; their results are never stored.
class Lanes {
 public:
  Lanes(const FieldKernel& kernel, const IntegratorSettings& s, const Positions& rest,
        const std::vector<int>& vertices, int begin, int end)
      : kernel_(kernel), s_(s), rest_(rest), vertices_(vertices), next_(begin), begin_(begin), end_(end),
        h0_(std::min(s.h_initial, s.h_max)), start_velocity_(start_velocities(kernel, rest, vertices, begin, end)) {
    for (int l = 0; l < kLanes; ++l) {
      t[l] = 0.0, h_next[l] = h0_;
      x.x[l] = x.y[l] = x.z[l] = 0.0;  // idle lanes evaluate a harmless point
      k1.x[l] = k1.y[l] = k1.z[l] = 0.0;
      load(l);
    }
  }

  bool active() const {
    for (int l = 0; l < kLanes; ++l)
      if (slot[l] >= 0) return true;
    return false;
  }

  // The step size of every lane (clipped to end at t = 1), the six stages, x_new and k7 = v(x_new, t + h)
  // (FSAL). A last step ends at t = 1 exactly, so the same evaluation gives δ for the band check of the lanes
  // that finish (no separate δ pass).
  VFSD_LANE_INLINE void stages() {
    VFSD_LANES {
      const double hl = live[l] != 0.0 ? h_next[l] : 0.0;
      const bool ends = live[l] != 0.0 && t[l] + hl >= 1.0 - 1e-14;
      h[l] = ends ? 1.0 - t[l] : hl;
      last[l] = ends ? 1.0 : 0.0;
    }
    combine(x, h, {a21}, {&k1}, xs);
    stage(c2, k2);
    combine(x, h, {a31, a32}, {&k1, &k2}, xs);
    stage(c3, k3);
    combine(x, h, {a41, a42, a43}, {&k1, &k2, &k3}, xs);
    stage(c4, k4);
    combine(x, h, {a51, a52, a53, a54}, {&k1, &k2, &k3, &k4}, xs);
    stage(c5, k5);
    combine(x, h, {a61, a62, a63, a64, a65}, {&k1, &k2, &k3, &k4, &k5}, xs);
    stage(1.0, k6);
    combine(x, h, {b1, b3, b4, b5, b6}, {&k1, &k3, &k4, &k5, &k6}, xn);
    VFSD_LANES { ts[l] = last[l] != 0.0 ? 1.0 : t[l] + h[l]; }
    kernel_.velocity(xn, ts, k7, &di, &dd);
  }

  // The max-norm error estimate relative to atol, and whether it and x_new are finite.
  VFSD_LANE_INLINE void error_estimate() {
    constexpr double kFiniteMax = std::numeric_limits<double>::max();
    const double atol = s_.atol;
    VFSD_LANES {
      const double ex = h[l] * (e1 * k1.x[l] + e3 * k3.x[l] + e4 * k4.x[l] + e5 * k5.x[l] + e6 * k6.x[l] +
                                e7 * k7.x[l]);
      const double ey = h[l] * (e1 * k1.y[l] + e3 * k3.y[l] + e4 * k4.y[l] + e5 * k5.y[l] + e6 * k6.y[l] +
                                e7 * k7.y[l]);
      const double ez = h[l] * (e1 * k1.z[l] + e3 * k3.z[l] + e4 * k4.z[l] + e5 * k5.z[l] + e6 * k6.z[l] +
                                e7 * k7.z[l]);
      const double ax = std::abs(ex), ay = std::abs(ey), az = std::abs(ez);
      err[l] = (ax > ay ? (ax > az ? ax : az) : (ay > az ? ay : az)) / atol;
      // |·| ≤ max is false for NaN and ±inf
      const bool ok = std::abs(err[l]) <= kFiniteMax && std::abs(xn.x[l] + xn.y[l] + xn.z[l]) <= kFiniteMax;
      finite[l] = ok ? 1.0 : 0.0;
    }
  }

  // Accept or reject every lane at once (idle lanes step h = 0 and stay where they are).
  VFSD_LANE_INLINE void accept_or_reject() {
    VFSD_LANES {
      y[l] = inv_fifth_root(finite[l] != 0.0 ? err[l] : 0.0);  // no NaN into its float-to-integer cast
      factor[l] = next_step_factor(err[l] <= 1.0, y[l], h[l], history.h_acc[l], history.y_acc[l], history.cap[l]);
    }
    const double h_max = s_.h_max;
    VFSD_LANES {
      // Every operand is loaded unconditionally, so GCC turns the selects into masked moves. A non-finite
      // lane counts as rejected, so its t stays the step's start for the message below.
      const bool ok = err[l] <= 1.0 && finite[l] != 0.0;
      record_step(ok, h[l], y[l], history.h_acc[l], history.y_acc[l], history.cap[l]);
      const double hl = h[l], tl = t[l], hn = hl * factor[l], lv = live[l], tn = last[l] != 0.0 ? 1.0 : tl + hl;
      const double nx = xn.x[l], ny = xn.y[l], nz = xn.z[l], vx = k7.x[l], vy = k7.y[l], vz = k7.z[l];
      const double ox = x.x[l], oy = x.y[l], oz = x.z[l], wx = k1.x[l], wy = k1.y[l], wz = k1.z[l];
      h_next[l] = ok ? (h_max < hn ? h_max : hn) : hn;  // std::min(hn, h_max) once accepted
      t[l] = ok ? tn : tl;
      x.x[l] = ok ? nx : ox, x.y[l] = ok ? ny : oy, x.z[l] = ok ? nz : oz;
      k1.x[l] = ok ? vx : wx, k1.y[l] = ok ? vy : wy, k1.z[l] = ok ? vz : wz;
      accepted[l] += ok ? lv : 0.0;
      rejected[l] += ok ? 0.0 : lv;
    }
  }

  // Throws for a failed lane (path_line_failure); stores a finished one with its band check at (x, t = 1)
  // and refills the lane.
  VFSD_LANE_INLINE void check_and_retire(Positions& out, std::vector<PathStats>& stats, std::vector<unsigned char>& violation) {
    // Which lanes need the scalar work below (a failure or a finished path line; about 2 of 16 per step), in a
    // vector loop: the scalar pass over every lane was a sixth of the driver's time on the 1M cylinder.
    const double h_min = s_.h_min, max_steps = s_.max_steps;
    VFSD_LANES {
      const bool failed = finite[l] == 0.0 || (!(err[l] <= 1.0) && h_next[l] < h_min) ||
                          accepted[l] + rejected[l] > max_steps;
      attend[l] = live[l] != 0.0 && (failed || t[l] >= 1.0) ? 1.0 : 0.0;
    }
    for (int l = 0; l < kLanes; ++l) {
      if (attend[l] == 0.0) continue;
      const int v = vertices_[slot[l]];
      const int steps = static_cast<int>(accepted[l] + rejected[l]);
      if (finite[l] == 0.0) fail(PathLineFailure::NonFinite, {t[l], v});
      if (!(err[l] <= 1.0) && h_next[l] < s_.h_min) fail(PathLineFailure::StepBelowHmin, {t[l], v, h_next[l]});
      if (steps > s_.max_steps) fail(PathLineFailure::TooManySteps, {t[l], v});
      if (t[l] >= 1.0) {
        out(v, 0) = x.x[l], out(v, 1) = x.y[l], out(v, 2) = x.z[l];
        stats[slot[l]] = PathStats{static_cast<int>(accepted[l]), static_cast<int>(rejected[l]), 1 + 6 * steps};
        violation[slot[l]] = di[l] <= 0.0 || dd[l] <= 0.0;
        load(l);
      }
    }
  }

 private:
  // Gives lane l the next path line of the range (or leaves it idle) with a fresh step history.
  void load(int l) {
    history.reset(l);  // idle lanes too: their factors are computed (and discarded)
    accepted[l] = rejected[l] = 0.0;
    if (next_ < end_) {
      slot[l] = next_++;
      live[l] = 1.0;
      t[l] = 0.0;
      h_next[l] = h0_;
      const int v = vertices_[slot[l]];
      x.x[l] = rest_(v, 0), x.y[l] = rest_(v, 1), x.z[l] = rest_(v, 2);
      const double* k = &start_velocity_[3 * static_cast<std::size_t>(slot[l] - begin_)];
      k1.x[l] = k[0], k1.y[l] = k[1], k1.z[l] = k[2];
    } else {
      slot[l] = -1;
      live[l] = 0.0;
    }
  }

  VFSD_LANE_INLINE void stage(double c, LanePoints& k) {
    VFSD_LANES { ts[l] = t[l] + c * h[l]; }
    kernel_.velocity(xs, ts, k);
  }

  [[noreturn]] void fail(PathLineFailure kind, const PathLineFailurePoint& at) const {
    throw IntegrationFailure(path_line_failure(kind, at, s_));
  }

  const FieldKernel& kernel_;
  const IntegratorSettings& s_;
  const Positions& rest_;
  const std::vector<int>& vertices_;
  int next_, begin_, end_;
  double h0_;
  std::vector<double> start_velocity_;

  int slot[kLanes];  // index into `vertices` of each lane's path line, −1 when idle
  LanePoints x, k1, k2, k3, k4, k5, k6, k7, xs, xn;
  LaneArray t, h, h_next, ts, di, dd;  // per lane: time, step, next step; stage time; δ
  // Plain arrays: GCC 12 vectorises over these. live: 1 for a lane with a path line, 0 when idle;
  // last: 1 for a step that ends at t = 1; accepted/rejected: step counts of the lane's path line.
  alignas(64) double err[kLanes], y[kLanes], factor[kLanes], finite[kLanes];
  alignas(64) double live[kLanes], last[kLanes], accepted[kLanes], rejected[kLanes], attend[kLanes];
  LaneHistory history;
};

}  // namespace

VFSD_DRIVER_CLONES
void integrate_path_lines(const FieldKernel& kernel, const IntegratorSettings& s, const Positions& rest,
                          const std::vector<int>& vertices, int begin, int end, Positions& out,
                          std::vector<PathStats>& stats, std::vector<unsigned char>& violation) {
  Lanes lanes(kernel, s, rest, vertices, begin, end);
  while (lanes.active()) {
    lanes.stages();
    lanes.error_estimate();
    lanes.accept_or_reject();
    lanes.check_and_retire(out, stats, violation);
  }
}

}  // namespace vfsd
