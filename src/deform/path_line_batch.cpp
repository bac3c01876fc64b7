#include "deform/path_line_batch.h"

#include <algorithm>
#include <cmath>

#include "deform/dopri5_tableau.h"

// The lane loops below vectorise (AVX-512/AVX2 clones chosen at load time, as in field_kernel.cpp);
// the per-lane bookkeeping (accept/reject, refill, errors) stays scalar.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define VFSD_DRIVER_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define VFSD_DRIVER_CLONES
#endif
#define VFSD_LANES _Pragma("omp simd") for (int l = 0; l < kLanes; ++l)

namespace vfsd {

namespace {
using namespace dopri5;

struct Lane {
  int slot = -1;  // index into `vertices`, −1 when idle
  PathStats stats;
};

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
inline void combine(const LanePoints& x, const LaneArray& h, const double (&a)[N], const LanePoints* const (&k)[N],
                    LanePoints& xs) {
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

}  // namespace

VFSD_DRIVER_CLONES
void integrate_path_lines(const FieldKernel& kernel, const IntegratorSettings& s, const Positions& rest,
                          const std::vector<int>& vertices, int begin, int end, Positions& out,
                          std::vector<PathStats>& stats, std::vector<unsigned char>& violation) {
  Lane lanes[kLanes];
  LanePoints x, k1, k2, k3, k4, k5, k6, k7, xs, xn;
  LaneArray t, h, h_next, ts, di, dd;  // per lane: time, step, next step; stage time; δ
  alignas(64) double err[kLanes], y[kLanes], factor[kLanes];  // plain arrays: GCC 12 vectorises over these
  LaneHistory history;
  bool last[kLanes];
  int next = begin;
  const double h0 = std::min(s.h_initial, s.h_max);

  // k1 = v(x₀, 0) of every path line of the range, in full batches up front: a lane refilled during
  // the run then needs no evaluation of its own (a call for the one or two lanes refilled per step
  // wasted the rest of its lanes, and came at almost every step).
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

  auto load = [&](int l) {
    Lane& L = lanes[l];
    history.reset(l);  // idle lanes too: their factors are computed (and discarded)
    if (next < end) {
      L = Lane{};
      L.slot = next++;
      L.stats.evaluations = 1;  // k1, from start_velocity
      t[l] = 0.0;
      h_next[l] = h0;
      const int v = vertices[L.slot];
      x.x[l] = rest(v, 0), x.y[l] = rest(v, 1), x.z[l] = rest(v, 2);
      const double* k = &start_velocity[3 * static_cast<std::size_t>(L.slot - begin)];
      k1.x[l] = k[0], k1.y[l] = k[1], k1.z[l] = k[2];
    } else {
      L.slot = -1;
    }
  };
  for (int l = 0; l < kLanes; ++l) {
    t[l] = 0.0, h_next[l] = h0;
    x.x[l] = x.y[l] = x.z[l] = 0.0;  // idle lanes evaluate a harmless point
    k1.x[l] = k1.y[l] = k1.z[l] = 0.0;
    load(l);
  }
  // Idle lanes keep their last state and step h = 0; their results are never stored.
  auto active = [&] {
    for (const Lane& L : lanes)
      if (L.slot >= 0) return true;
    return false;
  };
  auto stage = [&](double c, LanePoints& k) {
    VFSD_LANES { ts[l] = t[l] + c * h[l]; }
    kernel.velocity(xs, ts, k);
  };

  while (active()) {
    for (int l = 0; l < kLanes; ++l) {
      last[l] = false;
      h[l] = lanes[l].slot < 0 ? 0.0 : h_next[l];
      if (lanes[l].slot >= 0 && t[l] + h[l] >= 1.0 - 1e-14) {
        h[l] = 1.0 - t[l];
        last[l] = true;
      }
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
    // x_new and k7 = v(x_new, t + h) (FSAL). A last step ends at t = 1 exactly, so the same evaluation
    // gives δ for the band check of the lanes that finish (no separate δ pass).
    combine(x, h, {b1, b3, b4, b5, b6}, {&k1, &k3, &k4, &k5, &k6}, xn);
    for (int l = 0; l < kLanes; ++l) ts[l] = last[l] ? 1.0 : t[l] + h[l];
    kernel.velocity(xn, ts, k7, &di, &dd);
    const double atol = s.atol;
    VFSD_LANES {
      const double ex = h[l] * (e1 * k1.x[l] + e3 * k3.x[l] + e4 * k4.x[l] + e5 * k5.x[l] + e6 * k6.x[l] + e7 * k7.x[l]);
      const double ey = h[l] * (e1 * k1.y[l] + e3 * k3.y[l] + e4 * k4.y[l] + e5 * k5.y[l] + e6 * k6.y[l] + e7 * k7.y[l]);
      const double ez = h[l] * (e1 * k1.z[l] + e3 * k3.z[l] + e4 * k4.z[l] + e5 * k5.z[l] + e6 * k6.z[l] + e7 * k7.z[l]);
      const double ax = std::abs(ex), ay = std::abs(ey), az = std::abs(ez);
      err[l] = (ax > ay ? (ax > az ? ax : az) : (ay > az ? ay : az)) / atol;
    }
    VFSD_LANES {
      y[l] = inv_fifth_root(std::isfinite(err[l]) ? err[l] : 0.0);
      factor[l] = next_step_factor(err[l] <= 1.0, y[l], h[l], history.h_acc[l], history.y_acc[l], history.cap[l]);
    }
    for (int l = 0; l < kLanes; ++l) {
      Lane& L = lanes[l];
      if (L.slot < 0) continue;
      L.stats.evaluations += 6;
      if (!std::isfinite(err[l]) || !std::isfinite(xn.x[l] + xn.y[l] + xn.z[l]))
        VFSD_THROW(IntegrationFailure, "DOPRI5: non-finite state at t = ", t[l], " for vertex ", vertices[L.slot],
                   " (field singular? tubes touching?)");
      record_step(err[l] <= 1.0, h[l], y[l], history.h_acc[l], history.y_acc[l], history.cap[l]);
      if (err[l] <= 1.0) {
        t[l] = last[l] ? 1.0 : t[l] + h[l];
        x.x[l] = xn.x[l], x.y[l] = xn.y[l], x.z[l] = xn.z[l];
        k1.x[l] = k7.x[l], k1.y[l] = k7.y[l], k1.z[l] = k7.z[l];
        ++L.stats.accepted;
        h_next[l] = std::min(h[l] * factor[l], s.h_max);
      } else {
        ++L.stats.rejected;
        h_next[l] = h[l] * factor[l];
        if (h_next[l] < s.h_min)
          VFSD_THROW(IntegrationFailure, "DOPRI5: step ", h_next[l], " below h_min ", s.h_min, " at t = ", t[l],
                     " for vertex ", vertices[L.slot], " (atol ", s.atol,
                     "): the field is too steep here (tubes nearly touching?)");
      }
      if (L.stats.accepted + L.stats.rejected > s.max_steps)
        VFSD_THROW(IntegrationFailure, "DOPRI5: more than ", s.max_steps, " steps for vertex ", vertices[L.slot],
                   " (stuck at t = ", t[l], ", atol ", s.atol, ")");
      if (t[l] >= 1.0) {
        // Done: store with the band check at (x, t = 1), refill the lane.
        const int v = vertices[L.slot];
        out(v, 0) = x.x[l], out(v, 1) = x.y[l], out(v, 2) = x.z[l];
        stats[L.slot] = L.stats;
        violation[L.slot] = di[l] <= 0.0 || dd[l] <= 0.0;
        load(l);
      }
    }
  }
}

}  // namespace vfsd
