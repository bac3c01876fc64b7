#include "field/field_kernel.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "core/errors.h"
#include "field/segment_lanes_avx512.h"

// Each lane loop below is written so GCC vectorises it; the hot functions are cloned for AVX-512,
// AVX2 and baseline x86-64 and dispatched at load time (ifunc), so no -march flag is needed.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define VFSD_LANE_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define VFSD_LANE_CLONES
#endif
#define VFSD_LANES _Pragma("omp simd") for (int l = 0; l < kLanes; ++l)

namespace vfsd {

namespace {

// Cephes-style sincos: Cody–Waite reduction by π/2 in three parts, minimax polynomials on [−π/4, π/4].
constexpr double kTwoOverPi = 0.63661977236758134308;
constexpr double kPio2A = 1.57079625129699707031e+00;
constexpr double kPio2B = 7.54978941586159635336e-08;
constexpr double kPio2C = 5.39030285815811905290e-15;

inline void sincos_lane(double x, double& s, double& c) {
  // Branch-free so the lane loop vectorises: the quadrant q ∈ {0,1,2,3} is kept as a double.
  const double j = std::floor(x * kTwoOverPi + 0.5);
  const double r = ((x - j * kPio2A) - j * kPio2B) - j * kPio2C;
  const double z = r * r;
  const double ps = ((((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z + 2.75573136213857245213e-6) * z -
                        1.98412698295895385996e-4) * z + 8.33333333332211858878e-3) * z - 1.66666666666666307295e-1));
  const double pc = ((((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z - 2.75573141792967388112e-7) * z +
                         2.48015872888517045348e-5) * z - 1.38888888888730564116e-3) * z + 4.16666666666665929218e-2));
  const double sr = r + r * z * ps;
  const double cr = 1.0 - 0.5 * z + z * z * pc;
  const double q = j - 4.0 * std::floor(0.25 * j);
  const bool odd = q == 1.0 || q == 3.0;
  const double s1 = odd ? cr : sr;
  const double c1 = odd ? sr : cr;
  s = q >= 2.0 ? -s1 : s1;
  c = (q == 1.0 || q == 2.0) ? -c1 : c1;
}

// Approximate polygon distance (Eq. 6) and its gradient for every lane. k = 2 needs no square root
// per segment; other k use the stable m·(Σ (m/l)^k)^(−1/k) form.
struct DistanceLanes {
  LaneArray d, gx, gy, gz;
};

template <int K>
inline void polygon_distance_lanes(const double* __restrict px, const double* __restrict py, const double* __restrict pz,
                                   const double* __restrict sx, const double* __restrict sy, const double* __restrict sz,
                                   const double* __restrict il, const double* __restrict tol2, int n, int k,
                                   const LaneArray& x, const LaneArray& y, const LaneArray& z, DistanceLanes& out) {
  LaneArray s2, gx, gy, gz, on;
  VFSD_LANES { s2[l] = gx[l] = gy[l] = gz[l] = on[l] = 0.0; }
  if constexpr (K == 2) {
    // Segments outer, lanes inner (vectorised by omp simd; measured 1.8× fewer instructions than
    // vectorising an outer lane loop, which GCC 12 does poorly).
    for (int j = 0; j < n; ++j) {
      const double pxj = px[j], pyj = py[j], pzj = pz[j], sxj = sx[j], syj = sy[j], szj = sz[j], ilj = il[j],
                   tj = tol2[j];
#pragma omp simd
      for (int l = 0; l < kLanes; ++l) {
        const double xp = x[l] - pxj, yp = y[l] - pyj, zp = z[l] - pzj;
        const double tau0 = (xp * sxj + yp * syj + zp * szj) * ilj;
        const double tau1 = tau0 > 0.0 ? tau0 : 0.0;
        const double tau = tau1 < 1.0 ? tau1 : 1.0;
        const double rx = xp - tau * sxj, ry = yp - tau * syj, rz = zp - tau * szj;
        const double r2 = rx * rx + ry * ry + rz * rz;
        const bool off = r2 > tj;
        on[l] += off ? 0.0 : 1.0;
        const double inv = 1.0 / (off ? r2 : 1.0);
        const double inv2 = inv * inv;
        s2[l] += inv;
        gx[l] += rx * inv2;
        gy[l] += ry * inv2;
        gz[l] += rz * inv2;
      }
    }
    VFSD_LANES {
      const double d = 1.0 / std::sqrt(s2[l]);
      const double d3 = d * d * d;
      const bool hit = on[l] != 0.0;
      out.d[l] = hit ? 0.0 : d;
      out.gx[l] = hit ? 0.0 : d3 * gx[l];
      out.gy[l] = hit ? 0.0 : d3 * gy[l];
      out.gz[l] = hit ? 0.0 : d3 * gz[l];
    }
  } else {
    // Generic k: two passes (minimum first) to keep every power in range.
    LaneArray m;
    VFSD_LANES { m[l] = 1e300; }
    std::vector<double> len(static_cast<size_t>(n) * kLanes), rxs(len.size()), rys(len.size()), rzs(len.size());
    for (int j = 0; j < n; ++j) {
      VFSD_LANES {
        const double xp = x[l] - px[j], yp = y[l] - py[j], zp = z[l] - pz[j];
        double tau = (xp * sx[j] + yp * sy[j] + zp * sz[j]) * il[j];
        tau = tau < 0.0 ? 0.0 : (tau > 1.0 ? 1.0 : tau);
        const double rx = xp - tau * sx[j], ry = yp - tau * sy[j], rz = zp - tau * sz[j];
        const double r2 = rx * rx + ry * ry + rz * rz;
        if (!(r2 > tol2[j])) on[l] = 1.0;
        const double li = std::sqrt(r2);
        len[j * kLanes + l] = li;
        rxs[j * kLanes + l] = rx;
        rys[j * kLanes + l] = ry;
        rzs[j * kLanes + l] = rz;
        m[l] = li < m[l] ? li : m[l];
      }
    }
    for (int j = 0; j < n; ++j) VFSD_LANES { s2[l] += std::pow(m[l] / len[j * kLanes + l], k); }
    VFSD_LANES {
      out.d[l] = on[l] != 0.0 ? 0.0 : m[l] * std::pow(s2[l], -1.0 / k);
    }
    for (int j = 0; j < n; ++j) {
      VFSD_LANES {
        const double li = len[j * kLanes + l];
        if (on[l] != 0.0) continue;
        const double w = std::pow(out.d[l] / li, k + 1) / li;  // (d/l)^(k+1) ∇l, ∇l = r/l
        gx[l] += w * rxs[j * kLanes + l];
        gy[l] += w * rys[j * kLanes + l];
        gz[l] += w * rzs[j * kLanes + l];
      }
    }
    VFSD_LANES {
      out.gx[l] = gx[l];
      out.gy[l] = gy[l];
      out.gz[l] = gz[l];
    }
  }
}

}  // namespace

void lane_sincos(const LaneArray& x, LaneArray& s, LaneArray& c) { VFSD_LANES sincos_lane(x[l], s[l], c[l]); }

bool FieldKernel::supports(const DeformationField& field) {
  return field.field().kind != FieldKind::QuadraticTwist;
}

namespace {
// double → float without the undefined behaviour of an out-of-range cast (the float copies are in units
// of the polygon's extent, so only degenerate inputs come near FLT_MAX).
float to_float(double x) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(x > kMax ? kMax : (x < -kMax ? -kMax : x));
}
}  // namespace

const char* kernel_code_name(KernelCode code) {
  switch (code) {
    case KernelCode::Portable: return "portable";
    case KernelCode::Avx512Double: return "avx512-double";
    case KernelCode::Avx512Single: return "avx512-single";
  }
  return "?";
}

FieldKernel::Segments FieldKernel::pack(const PolygonDistance& poly) {
  Segments s;
  s.n = static_cast<int>(poly.segments().size());
  if (s.n > 0) s.ox = poly.segments()[0].p.x(), s.oy = poly.segments()[0].p.y(), s.oz = poly.segments()[0].p.z();
  const Eigen::Vector3d o(s.ox, s.oy, s.oz);
  for (const auto& seg : poly.segments()) s.extent = std::max(s.extent, (seg.p - o).norm());
  const double unit = s.extent > 0.0 ? s.extent : 1.0;  // length unit of the float copies
  s.unit = unit;
  for (const auto& seg : poly.segments()) {
    s.px.push_back(seg.p.x());
    s.py.push_back(seg.p.y());
    s.pz.push_back(seg.p.z());
    s.sx.push_back(seg.s.x());
    s.sy.push_back(seg.s.y());
    s.sz.push_back(seg.s.z());
    s.inv_len2.push_back(seg.degenerate ? 0.0 : seg.inv_len2);
    const double tol = std::max(seg.on_curve_tol, 1e-300);
    s.tol2.push_back(tol * tol);
    const Eigen::Vector3d p = seg.p - o;
    const double il0 = seg.degenerate ? 0.0 : seg.inv_len2;
    s.rpx.push_back(p.x()), s.rpy.push_back(p.y()), s.rpz.push_back(p.z());
    s.ux.push_back(seg.s.x() * il0), s.uy.push_back(seg.s.y() * il0), s.uz.push_back(seg.s.z() * il0);
    // Float copies in units of the extent E: p/E, s/E, ŝ·E, tol/E.
    s.fpx.push_back(to_float(p.x() / unit));
    s.fpy.push_back(to_float(p.y() / unit));
    s.fpz.push_back(to_float(p.z() / unit));
    s.fsx.push_back(to_float(seg.s.x() / unit));
    s.fsy.push_back(to_float(seg.s.y() / unit));
    s.fsz.push_back(to_float(seg.s.z() / unit));
    s.fux.push_back(to_float(seg.s.x() * il0 * unit));
    s.fuy.push_back(to_float(seg.s.y() * il0 * unit));
    s.fuz.push_back(to_float(seg.s.z() * il0 * unit));
    // On the curve in float: within a few float ulps of the polygon's extent (double resolves far less).
    const double ftol =
        std::max(tol / unit, 8.0 * std::numeric_limits<float>::epsilon() * ((p.norm() + seg.s.norm()) / unit + 1e-30));
    s.ftol2.push_back(to_float(ftol * ftol));
  }
  return s;
}

FieldKernel::FieldKernel(const DeformationField& field, KernelPath path) {
  VFSD_CHECK(supports(field), "field kernel: the quadratic twist field is evaluated by the scalar path");
  inner_ = pack(field.inner());
  outer_ = pack(field.outer());
  params_ = field.params();
  k_ = field.inner().k();
  VFSD_CHECK(field.outer().k() == k_, "field kernel: inner and outer polygons must share k");
  if (k_ == 2 && path != KernelPath::Portable && detail::avx512_available()) {
    const double extent = std::max({inner_.extent, outer_.extent, 1e-300});
    static_assert(kLanes == detail::kPairLanes, "the explicit loops take kPairLanes points per call");
    const bool single_ok = std::min(params_.t_inner, params_.t_outer) >= kSingleMinThreshold * extent;
    code_ = path == KernelPath::Fastest && single_ok ? KernelCode::Avx512Single : KernelCode::Avx512Double;
  }
  const RigidMotion& m = field.motion();
  const MotionField& f = field.field();
  rotation_ = f.kind == FieldKind::Rotation;
  cx_ = f.centre.x(), cy_ = f.centre.y(), cz_ = f.centre.z();
  ax_ = f.direction.x(), ay_ = f.direction.y(), az_ = f.direction.z();
  magnitude_ = f.magnitude;
  angle_ = m.angle;
  ox_ = m.offset.x(), oy_ = m.offset.y(), oz_ = m.offset.z();
  VFSD_CHECK(!rotation_ || (m.centre - f.centre).norm() == 0.0, "field kernel: rotation centre mismatch");
}

namespace {

// What velocity_lanes needs from a FieldKernel: segment arrays for the portable and the explicit loops, the motion.
struct KernelContext {
  const double *ipx, *ipy, *ipz, *isx, *isy, *isz, *iil, *itol;
  const double *opx, *opy, *opz, *osx, *osy, *osz, *oil, *otol;
  int ni, no, k;
  KernelCode code;
  bool rotation;
  double cx, cy, cz, ax, ay, az, angle, ox, oy, oz;
  detail::SegmentSoA<double> dinner, douter;  // used when code is Avx512Double
  detail::SegmentSoA<float> finner, fouter;   // used when code is Avx512Single
};

VFSD_LANE_CLONES
void distances_lanes(const KernelContext& c, const LanePoints& p, const LaneArray& t, DistanceLanes& di,
                     DistanceLanes& dd) {
  // Inner polygon at time t: evaluate d_i⁰ at T_t⁻¹x, rotate the gradient back by R_t.
  LanePoints q;
  LaneArray sn, cs;
  if (c.rotation) {
    LaneArray phi;
    VFSD_LANES { phi[l] = t[l] * c.angle; }
    lane_sincos(phi, sn, cs);
    VFSD_LANES {
      // Rodrigues with −φ: R(−φ)v = v cosφ − (â×v) sinφ + â(â·v)(1−cosφ).
      const double vx = p.x[l] - c.cx, vy = p.y[l] - c.cy, vz = p.z[l] - c.cz;
      const double kx = c.ay * vz - c.az * vy, ky = c.az * vx - c.ax * vz, kz = c.ax * vy - c.ay * vx;
      const double ad = (c.ax * vx + c.ay * vy + c.az * vz) * (1.0 - cs[l]);
      q.x[l] = vx * cs[l] - kx * sn[l] + c.ax * ad + c.cx;
      q.y[l] = vy * cs[l] - ky * sn[l] + c.ay * ad + c.cy;
      q.z[l] = vz * cs[l] - kz * sn[l] + c.az * ad + c.cz;
    }
  } else {
    VFSD_LANES {
      q.x[l] = p.x[l] - t[l] * c.ox;
      q.y[l] = p.y[l] - t[l] * c.oy;
      q.z[l] = p.z[l] - t[l] * c.oz;
    }
  }
  if (c.code != KernelCode::Portable) {
    detail::PolygonLanes oi{di.d.v.data(), di.gx.v.data(), di.gy.v.data(), di.gz.v.data()};
    detail::PolygonLanes oo{dd.d.v.data(), dd.gx.v.data(), dd.gy.v.data(), dd.gz.v.data()};
    const detail::PointLanes pq{q.x.v.data(), q.y.v.data(), q.z.v.data()}, pp{p.x.v.data(), p.y.v.data(), p.z.v.data()};
    if (c.code == KernelCode::Avx512Single) {
      detail::polygon_pair_distance2_avx512(c.finner, pq, oi, c.fouter, pp, oo);
    } else {
      detail::polygon_pair_distance2_avx512(c.dinner, pq, oi, c.douter, pp, oo);
    }
  } else if (c.k == 2) {
    polygon_distance_lanes<2>(c.ipx, c.ipy, c.ipz, c.isx, c.isy, c.isz, c.iil, c.itol, c.ni, 2, q.x, q.y, q.z, di);
    polygon_distance_lanes<2>(c.opx, c.opy, c.opz, c.osx, c.osy, c.osz, c.oil, c.otol, c.no, 2, p.x, p.y, p.z, dd);
  } else {
    polygon_distance_lanes<0>(c.ipx, c.ipy, c.ipz, c.isx, c.isy, c.isz, c.iil, c.itol, c.ni, c.k, q.x, q.y, q.z, di);
    polygon_distance_lanes<0>(c.opx, c.opy, c.opz, c.osx, c.osy, c.osz, c.oil, c.otol, c.no, c.k, p.x, p.y, p.z, dd);
  }
  if (c.rotation) {
    VFSD_LANES {
      // R(φ)g = g cosφ + (â×g) sinφ + â(â·g)(1−cosφ).
      const double gx = di.gx[l], gy = di.gy[l], gz = di.gz[l];
      const double kx = c.ay * gz - c.az * gy, ky = c.az * gx - c.ax * gz, kz = c.ax * gy - c.ay * gx;
      const double ad = (c.ax * gx + c.ay * gy + c.az * gz) * (1.0 - cs[l]);
      di.gx[l] = gx * cs[l] + kx * sn[l] + c.ax * ad;
      di.gy[l] = gy * cs[l] + ky * sn[l] + c.ay * ad;
      di.gz[l] = gz * cs[l] + kz * sn[l] + c.az * ad;
    }
  }
}

VFSD_LANE_CLONES
void velocity_lanes(const KernelContext& c, const BlendParams& bp, double magnitude, const LanePoints& p,
                    const LaneArray& t, LanePoints& v, LaneArray* delta_inner, LaneArray* delta_outer) {
  DistanceLanes di, dd;
  distances_lanes(c, p, t, di, dd);
  if (delta_inner) VFSD_LANES { (*delta_inner)[l] = di.d[l] - bp.t_inner; }
  if (delta_outer) VFSD_LANES { (*delta_outer)[l] = dd.d[l] - bp.t_outer; }
  const double r = bp.w_outer / bp.w_inner, inv_r = bp.w_inner / bp.w_outer;
  // Plain pointers: GCC 12 does not vectorise loads from the DistanceLanes members here ("no vectype").
  const double *did = di.d.v.data(), *dix = di.gx.v.data(), *diy = di.gy.v.data(), *diz = di.gz.v.data();
  const double *ddd = dd.d.v.data(), *ddx = dd.gx.v.data(), *ddy = dd.gy.v.data(), *ddz = dd.gz.v.data();
  LaneArray b, gbx, gby, gbz;
  VFSD_LANES {
    // Blend (Eq. 7) and ∇b = 3(β/δ_o ∇d_o − β/δ_i ∇d_i), formed through the bounded ratio q as in blend.cpp.
    const double a = did[l] - bp.t_inner, o = ddd[l] - bp.t_outer;
    const bool in_inner = a <= 0.0, in_outer = !in_inner && o <= 0.0;
    const double as = in_inner || in_outer ? 1.0 : a, os = in_inner || in_outer ? 1.0 : o;
    // Three divisions (both selects are evaluated in the vector loop): 1/δ_i, 1/δ_o and 1/(1 + z), with
    // z = ρ = r q³ where ρ ≤ 1 and z = σ = 1/ρ = q⁻³/r otherwise, so nothing overflows.
    const double inv_as = 1.0 / as, inv_os = 1.0 / os;
    const double q = as * inv_os, qi = os * inv_as;
    const double rho = r * q * q * q;
    const bool small = rho <= 1.0;
    const double z = small ? rho : inv_r * qi * qi * qi;
    const double u = 1.0 / (1.0 + z), u2 = u * u;  // 1/(1 + z) and 1/den
    const double b0 = small ? u : z * u;
    // 3β/δ_i and 3β/δ_o, zero where b is constant
    const double w = in_inner || in_outer ? 0.0 : 3.0;
    const double bi = w * u2 * (small ? r * q * q * inv_os : inv_r * qi * qi * qi * inv_as);
    const double bo = w * u2 * (small ? r * q * q * q * inv_os : inv_r * qi * qi * inv_as);
    b[l] = in_inner ? 1.0 : (in_outer ? 0.0 : b0);
    gbx[l] = bo * ddx[l] - bi * dix[l];
    gby[l] = bo * ddy[l] - bi * diy[l];
    gbz[l] = bo * ddz[l] - bi * diz[l];
  }
  if (c.rotation) {
    VFSD_LANES {
      // v = θ[ b² (â×y) + ½ b ∇b × (2 s y⊥ − |y⊥|² â) ]
      const double yx = p.x[l] - c.cx, yy = p.y[l] - c.cy, yz = p.z[l] - c.cz;
      const double s = c.ax * yx + c.ay * yy + c.az * yz;
      const double px = yx - s * c.ax, py = yy - s * c.ay, pz = yz - s * c.az;
      const double pp = px * px + py * py + pz * pz;
      const double wx = 2.0 * s * px - pp * c.ax, wy = 2.0 * s * py - pp * c.ay, wz = 2.0 * s * pz - pp * c.az;
      const double b2 = b[l] * b[l], hb = 0.5 * b[l];
      v.x[l] = magnitude * (b2 * (c.ay * yz - c.az * yy) + hb * (gby[l] * wz - gbz[l] * wy));
      v.y[l] = magnitude * (b2 * (c.az * yx - c.ax * yz) + hb * (gbz[l] * wx - gbx[l] * wz));
      v.z[l] = magnitude * (b2 * (c.ax * yy - c.ay * yx) + hb * (gbx[l] * wy - gby[l] * wx));
    }
  } else {
    VFSD_LANES {
      // v = L[ b² d̂ + b ∇b × (d̂ × y) ]
      const double yx = p.x[l] - c.cx, yy = p.y[l] - c.cy, yz = p.z[l] - c.cz;
      const double wx = c.ay * yz - c.az * yy, wy = c.az * yx - c.ax * yz, wz = c.ax * yy - c.ay * yx;
      const double b2 = b[l] * b[l];
      v.x[l] = magnitude * (b2 * c.ax + b[l] * (gby[l] * wz - gbz[l] * wy));
      v.y[l] = magnitude * (b2 * c.ay + b[l] * (gbz[l] * wx - gbx[l] * wz));
      v.z[l] = magnitude * (b2 * c.az + b[l] * (gbx[l] * wy - gby[l] * wx));
    }
  }
}

}  // namespace

detail::SegmentSoA<double> FieldKernel::double_view(const Segments& s) {
  return {s.rpx.data(), s.rpy.data(), s.rpz.data(), s.sx.data(), s.sy.data(), s.sz.data(), s.ux.data(),
          s.uy.data(),  s.uz.data(),  s.tol2.data(), s.ox, s.oy, s.oz, 1.0, s.n};
}

detail::SegmentSoA<float> FieldKernel::single_view(const Segments& s) {
  return {s.fpx.data(), s.fpy.data(), s.fpz.data(), s.fsx.data(), s.fsy.data(), s.fsz.data(), s.fux.data(),
          s.fuy.data(), s.fuz.data(), s.ftol2.data(), s.ox, s.oy, s.oz, s.unit, s.n};
}

void FieldKernel::velocity(const LanePoints& p, const LaneArray& t, LanePoints& v, LaneArray* delta_inner,
                           LaneArray* delta_outer) const {
  const KernelContext c{inner_.px.data(),       inner_.py.data(),      inner_.pz.data(),     inner_.sx.data(),
                        inner_.sy.data(),       inner_.sz.data(),      inner_.inv_len2.data(), inner_.tol2.data(),
                        outer_.px.data(),       outer_.py.data(),      outer_.pz.data(),     outer_.sx.data(),
                        outer_.sy.data(),       outer_.sz.data(),      outer_.inv_len2.data(), outer_.tol2.data(),
                        inner_.n,               outer_.n,              k_,                   code_,
                        rotation_,              cx_,                   cy_,                  cz_,
                        ax_,                    ay_,                   az_,                  angle_,
                        ox_,                    oy_,                   oz_,                  double_view(inner_),
                        double_view(outer_),    single_view(inner_),   single_view(outer_)};
  velocity_lanes(c, params_, magnitude_, p, t, v, delta_inner, delta_outer);
}

}  // namespace vfsd
