#include "deform/path_line_batch.h"

#include "deform/dopri5_tableau.h"

#include <algorithm>
#include <cmath>

namespace vfsd {

namespace {
using namespace dopri5;

struct Lane {
  int slot = -1;         // index into `vertices`, −1 when idle
  double t = 0, h = 0;
  bool needs_k1 = false;
  PathStats stats;
};
}  // namespace

void integrate_path_lines(const FieldKernel& kernel, const IntegratorSettings& s, const Positions& rest,
                          const std::vector<int>& vertices, int begin, int end, Positions& out,
                          std::vector<PathStats>& stats, std::vector<unsigned char>& violation) {
  Lane lanes[kLanes];
  LanePoints x, k1, k2, k3, k4, k5, k6, k7, xs, xn;
  LaneArray ts, h;
  int next = begin;
  const double h0 = std::min(s.h_initial, s.h_max);

  auto load = [&](int l) {
    Lane& L = lanes[l];
    if (next < end) {
      L = Lane{};
      L.slot = next++;
      L.h = h0;
      L.needs_k1 = true;
      const int v = vertices[L.slot];
      x.x[l] = rest(v, 0), x.y[l] = rest(v, 1), x.z[l] = rest(v, 2);
    } else {
      L.slot = -1;
    }
  };
  for (int l = 0; l < kLanes; ++l) {
    load(l);
    if (lanes[l].slot < 0) x.x[l] = x.y[l] = x.z[l] = 0.0;  // idle lanes evaluate a harmless point
  }
  // Idle lanes keep their last state and step; their results are never stored.
  auto active = [&] {
    for (const Lane& L : lanes)
      if (L.slot >= 0) return true;
    return false;
  };
  auto stage = [&](LanePoints& k, double c, auto&& combine) {
    for (int l = 0; l < kLanes; ++l) {
      double dx, dy, dz;
      combine(l, dx, dy, dz);
      xs.x[l] = x.x[l] + h[l] * dx;
      xs.y[l] = x.y[l] + h[l] * dy;
      xs.z[l] = x.z[l] + h[l] * dz;
      ts[l] = lanes[l].t + c * h[l];
    }
    kernel.velocity(xs, ts, k);
  };

  while (active()) {
    bool any_new = false;
    for (const Lane& L : lanes) any_new |= L.slot >= 0 && L.needs_k1;
    if (any_new) {
      LaneArray t0;
      for (int l = 0; l < kLanes; ++l) t0[l] = lanes[l].t;
      LanePoints fresh;
      kernel.velocity(x, t0, fresh);
      for (int l = 0; l < kLanes; ++l) {
        if (lanes[l].slot < 0 || !lanes[l].needs_k1) continue;
        k1.x[l] = fresh.x[l], k1.y[l] = fresh.y[l], k1.z[l] = fresh.z[l];
        lanes[l].needs_k1 = false;
        lanes[l].stats.evaluations += 1;
      }
    }
    bool last[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      Lane& L = lanes[l];
      last[l] = false;
      if (L.slot < 0) {
        h[l] = 0.0;
        continue;
      }
      h[l] = L.h;
      if (L.t + h[l] >= 1.0 - 1e-14) {
        h[l] = 1.0 - L.t;
        last[l] = true;
      }
    }
#define VFSD_COMB(expr_x, expr_y, expr_z) [&](int l, double& dx, double& dy, double& dz) { dx = expr_x; dy = expr_y; dz = expr_z; }
    stage(k2, c2, VFSD_COMB(a21 * k1.x[l], a21 * k1.y[l], a21 * k1.z[l]));
    stage(k3, c3, VFSD_COMB(a31 * k1.x[l] + a32 * k2.x[l], a31 * k1.y[l] + a32 * k2.y[l], a31 * k1.z[l] + a32 * k2.z[l]));
    stage(k4, c4, VFSD_COMB(a41 * k1.x[l] + a42 * k2.x[l] + a43 * k3.x[l], a41 * k1.y[l] + a42 * k2.y[l] + a43 * k3.y[l],
                            a41 * k1.z[l] + a42 * k2.z[l] + a43 * k3.z[l]));
    stage(k5, c5, VFSD_COMB(a51 * k1.x[l] + a52 * k2.x[l] + a53 * k3.x[l] + a54 * k4.x[l],
                            a51 * k1.y[l] + a52 * k2.y[l] + a53 * k3.y[l] + a54 * k4.y[l],
                            a51 * k1.z[l] + a52 * k2.z[l] + a53 * k3.z[l] + a54 * k4.z[l]));
    stage(k6, 1.0, VFSD_COMB(a61 * k1.x[l] + a62 * k2.x[l] + a63 * k3.x[l] + a64 * k4.x[l] + a65 * k5.x[l],
                             a61 * k1.y[l] + a62 * k2.y[l] + a63 * k3.y[l] + a64 * k4.y[l] + a65 * k5.y[l],
                             a61 * k1.z[l] + a62 * k2.z[l] + a63 * k3.z[l] + a64 * k4.z[l] + a65 * k5.z[l]));
    // x_new, evaluated at t + h (k7, FSAL).
    stage(k7, 1.0, VFSD_COMB(b1 * k1.x[l] + b3 * k3.x[l] + b4 * k4.x[l] + b5 * k5.x[l] + b6 * k6.x[l],
                             b1 * k1.y[l] + b3 * k3.y[l] + b4 * k4.y[l] + b5 * k5.y[l] + b6 * k6.y[l],
                             b1 * k1.z[l] + b3 * k3.z[l] + b4 * k4.z[l] + b5 * k5.z[l] + b6 * k6.z[l]));
#undef VFSD_COMB
    xn = xs;  // stage() left x + h Σ b k in xs
    for (int l = 0; l < kLanes; ++l) {
      Lane& L = lanes[l];
      if (L.slot < 0) continue;
      L.stats.evaluations += 6;
      const double ex = h[l] * (e1 * k1.x[l] + e3 * k3.x[l] + e4 * k4.x[l] + e5 * k5.x[l] + e6 * k6.x[l] + e7 * k7.x[l]);
      const double ey = h[l] * (e1 * k1.y[l] + e3 * k3.y[l] + e4 * k4.y[l] + e5 * k5.y[l] + e6 * k6.y[l] + e7 * k7.y[l]);
      const double ez = h[l] * (e1 * k1.z[l] + e3 * k3.z[l] + e4 * k4.z[l] + e5 * k5.z[l] + e6 * k6.z[l] + e7 * k7.z[l]);
      const double err = std::max({std::abs(ex), std::abs(ey), std::abs(ez)}) / s.atol;
      if (!std::isfinite(err) || !std::isfinite(xn.x[l] + xn.y[l] + xn.z[l]))
        VFSD_THROW(IntegrationFailure, "DOPRI5: non-finite state at t = ", L.t, " for vertex ", vertices[L.slot],
                   " (field singular? tubes touching?)");
      const double factor = err == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
      if (err <= 1.0) {
        L.t = last[l] ? 1.0 : L.t + h[l];
        x.x[l] = xn.x[l], x.y[l] = xn.y[l], x.z[l] = xn.z[l];
        k1.x[l] = k7.x[l], k1.y[l] = k7.y[l], k1.z[l] = k7.z[l];
        ++L.stats.accepted;
        L.h = std::min(h[l] * factor, s.h_max);
      } else {
        ++L.stats.rejected;
        L.h = h[l] * std::min(factor, 1.0);
        if (L.h < s.h_min)
          VFSD_THROW(IntegrationFailure, "DOPRI5: step ", L.h, " below h_min ", s.h_min, " at t = ", L.t, " for vertex ",
                     vertices[L.slot], " (atol ", s.atol, "): the field is too steep here (tubes nearly touching?)");
      }
      if (L.stats.accepted + L.stats.rejected > s.max_steps)
        VFSD_THROW(IntegrationFailure, "DOPRI5: more than ", s.max_steps, " steps for vertex ", vertices[L.slot],
                   " (stuck at t = ", L.t, ", atol ", s.atol, ")");
    }
    // Finished lanes: band check at t = 1, store, refill.
    bool finished_any = false;
    for (const Lane& L : lanes) finished_any |= L.slot >= 0 && L.t >= 1.0;
    if (finished_any) {
      LaneArray one, di, dd;
      for (int l = 0; l < kLanes; ++l) one[l] = 1.0;
      kernel.deltas(x, one, di, dd);
      for (int l = 0; l < kLanes; ++l) {
        Lane& L = lanes[l];
        if (L.slot < 0 || L.t < 1.0) continue;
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
