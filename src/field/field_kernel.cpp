#include "field/field_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <memory>
#include <vector>

#include "core/errors.h"
#include "field/segment_lanes_avx512.h"
#include "field/segment_lanes_simd.h"
#include "field/simd_target.h"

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

// Lane scratch of one evaluation as plain arrays: LaneArray zero-fills, and that fill (a `rep stos` of
// 1 KB per evaluation) was 5 % of the dragon stand-in's profile. Every loop below writes them before it
// reads them.
using Lanes = double[kLanes];

// Approximate polygon distance (Eq. 6) and its gradient for every lane. k = 2 needs no square root
// per segment; other k use the stable m·(Σ (m/l)^k)^(−1/k) form.
struct DistanceLanes {
  alignas(64) Lanes d;
  alignas(64) Lanes gx;
  alignas(64) Lanes gy;
  alignas(64) Lanes gz;
};

template <int K>
inline void polygon_distance_lanes(const double* __restrict px, const double* __restrict py, const double* __restrict pz,
                                   const double* __restrict sx, const double* __restrict sy, const double* __restrict sz,
                                   const double* __restrict il, const double* __restrict tol2, int n, int k,
                                   const double* __restrict x, const double* __restrict y,
                                   const double* __restrict z, DistanceLanes& out) {
  alignas(64) Lanes s2, gx, gy, gz, on;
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
    alignas(64) Lanes m;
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

// One polygon's segments in the layouts the lane loops read.
struct Segments {
  // The portable loop: absolute points, s and 1/|s|².
  std::vector<double> px, py, pz, sx, sy, sz, inv_len2, tol2;
  // The explicit loops: records (detail::RecordField) of the points relative to the origin o (the first
  // point), s, ŝ = s/|s|² and the tolerance² (widened to float resolution in the float copy).
  std::vector<double> records;
  std::vector<float> frecords;
  double ox = 0, oy = 0, oz = 0, extent = 0, unit = 1;  // unit: length unit of the float copies (extent)
  int n = 0;
};

Segments pack(const PolygonDistance& poly) {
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
    // On the curve in float: within a few float ulps of the polygon's extent (double resolves far less).
    const double ftol =
        std::max(tol / unit, 8.0 * std::numeric_limits<float>::epsilon() * ((p.norm() + seg.s.norm()) / unit + 1e-30));
    // Records in RecordField order; the float copy in units of the extent E: p/E, s/E, ŝ·E, tol²/E².
    const double record[] = {p.x(),          p.y(),          p.z(),          seg.s.x(),      seg.s.y(),
                             seg.s.z(),      seg.s.x() * il0, seg.s.y() * il0, seg.s.z() * il0, tol * tol};
    const double frecord[] = {p.x() / unit,    p.y() / unit,    p.z() / unit,    seg.s.x() / unit,
                              seg.s.y() / unit, seg.s.z() / unit, seg.s.x() * il0 * unit, seg.s.y() * il0 * unit,
                              seg.s.z() * il0 * unit, ftol * ftol};
    static_assert(std::size(record) == detail::kTol2 + 1 && std::size(frecord) == std::size(record));
    for (int f = 0; f < detail::kRecordStride; ++f) {
      s.records.push_back(f < std::ssize(record) ? record[f] : 0.0);
      s.frecords.push_back(f < std::ssize(frecord) ? to_float(frecord[f]) : 0.0f);
    }
  }
  return s;
}

detail::SegmentRecords<double> double_view(const Segments& s) { return {s.records.data(), s.ox, s.oy, s.oz, 1.0, s.n}; }

detail::SegmentRecords<float> single_view(const Segments& s) {
  return {s.frecords.data(), s.ox, s.oy, s.oz, s.unit, s.n};
}

// What velocity_lanes needs from a FieldKernel: segment arrays for the portable and the explicit loops, the motion.
struct KernelContext {
  const double *ipx, *ipy, *ipz, *isx, *isy, *isz, *iil, *itol;
  const double *opx, *opy, *opz, *osx, *osy, *osz, *oil, *otol;
  int ni, no, k;
  KernelCode code;
  bool rotation;
  double cx, cy, cz, ax, ay, az, angle, ox, oy, oz;
  detail::SegmentRecords<double> dinner, douter;  // used by the double SIMD codes
  detail::SegmentRecords<float> finner, fouter;   // used by the single SIMD codes
  detail::PairDistanceFn<double> pair_double;     // the double SIMD code (Highway or AVX-512 intrinsics)
  detail::PairDistanceFn<float> pair_single;      // the single SIMD code
};

}  // namespace

namespace detail {
// Everything an evaluation reads; `context` points into `inner` and `outer`, so a state is never copied
// or moved once built (FieldKernel shares it).
struct KernelState {
  Segments inner, outer;
  KernelContext context;
  BlendParams params;
  double magnitude = 0;  // θ or L
  KernelState() = default;
  KernelState(const KernelState&) = delete;
  KernelState& operator=(const KernelState&) = delete;
};
}  // namespace detail

namespace {
void avx512_intrinsics_double(const detail::SegmentRecords<double>& a, const detail::PointLanes& pa,
                              detail::PolygonLanes& da, const detail::SegmentRecords<double>& b,
                              const detail::PointLanes& pb, detail::PolygonLanes& db) {
  detail::polygon_pair_distance2_avx512(a, pa, da, b, pb, db);
}
void avx512_intrinsics_single(const detail::SegmentRecords<float>& a, const detail::PointLanes& pa,
                              detail::PolygonLanes& da, const detail::SegmentRecords<float>& b,
                              const detail::PointLanes& pb, detail::PolygonLanes& db) {
  detail::polygon_pair_distance2_avx512(a, pa, da, b, pb, db);
}
}  // namespace

std::vector<std::string> field_kernel_simd_targets() {
  std::vector<int64_t> bits;
  for (const auto& l : detail::simd_segment_loops()) bits.push_back(l.target);
  return simd_supported_names(bits);
}

FieldKernel::FieldKernel(const DeformationField& field, KernelPath path, std::string_view simd_target) {
  VFSD_CHECK(supports(field), "field kernel: the quadratic twist field is evaluated by the scalar path");
  auto state = std::make_shared<detail::KernelState>();
  state->inner = pack(field.inner());
  state->outer = pack(field.outer());
  state->params = field.params();
  const Segments &in = state->inner, &out = state->outer;
  const int k = field.inner().k();
  VFSD_CHECK(field.outer().k() == k, "field kernel: inner and outer polygons must share k");
  detail::PairDistanceFn<double> pair_double = nullptr;
  detail::PairDistanceFn<float> pair_single = nullptr;
  if (k == 2 && path != KernelPath::Portable) {
    const double extent = std::max({in.extent, out.extent, 1e-300});
    static_assert(kLanes == detail::kPairLanes, "the explicit loops take kPairLanes points per call");
    const bool single = path == KernelPath::Fastest &&
                        std::min(state->params.t_inner, state->params.t_outer) >= kSingleMinThreshold * extent;
    std::string target;
    if (simd_target == kAvx512IntrinsicsTarget) {
      VFSD_CHECK(detail::avx512_available(), "field kernel: SIMD target '", simd_target,
                 "' needs AVX-512F/DQ, which this CPU lacks");
      pair_double = &avx512_intrinsics_double;
      pair_single = &avx512_intrinsics_single;
      code_ = single ? KernelCode::Avx512Single : KernelCode::Avx512Double;
      target = std::string(kAvx512IntrinsicsTarget);
    } else {
      const detail::SimdSegmentLoop loop = detail::simd_segment_loop(simd_target);
      pair_double = loop.dbl;
      pair_single = loop.single;
      code_ = single ? KernelCode::SimdSingle : KernelCode::SimdDouble;
      target = simd_target_name(loop.target);
      // On AVX-512 the hand-written loops run: they give the same bits as Highway's avx3 loops and were
      // faster in every same-run comparison (23 points, one thread, thread CPU time, issue 21): float
      // 63.4M against 58.9M and 66.7M against 62.1M evaluations/s, double 39.6M against 37.0–37.7M
      // (Highway's sums go through memory before the double finish). A named target (tests,
      // benchmarks) is always Highway's. The CPU and the VFSD_SIMD_TARGET cap decide, not which targets
      // Highway compiled (sanitizer builds compile its baseline target only, see CMakeLists.txt).
      const bool avx512_allowed = (simd_allowed_targets() & simd_target_bit("avx3")) != 0;
      if (simd_target.empty() && avx512_allowed && detail::avx512_available()) {
        pair_single = &avx512_intrinsics_single;
        pair_double = &avx512_intrinsics_double;
        code_ = single ? KernelCode::Avx512Single : KernelCode::Avx512Double;
        target = std::string(kAvx512IntrinsicsTarget);
      }
    }
    code_name_ = target + (single ? "-single" : "-double");
  }
  const RigidMotion& m = field.motion();
  const MotionField& f = field.field();
  const bool rotation = f.kind == FieldKind::Rotation;
  VFSD_CHECK(!rotation || (m.centre - f.centre).norm() == 0.0, "field kernel: rotation centre mismatch");
  state->magnitude = f.magnitude;
  state->context = KernelContext{in.px.data(),  in.py.data(),  in.pz.data(),  in.sx.data(),  in.sy.data(),
                                 in.sz.data(),  in.inv_len2.data(), in.tol2.data(), out.px.data(), out.py.data(),
                                 out.pz.data(), out.sx.data(), out.sy.data(), out.sz.data(), out.inv_len2.data(),
                                 out.tol2.data(), in.n, out.n, k, code_, rotation, f.centre.x(), f.centre.y(),
                                 f.centre.z(), f.direction.x(), f.direction.y(), f.direction.z(), m.angle,
                                 m.offset.x(), m.offset.y(), m.offset.z(), double_view(in), double_view(out),
                                 single_view(in), single_view(out), pair_double, pair_single};
  state_ = std::move(state);
}

namespace {

VFSD_LANE_CLONES
void distances_lanes(const KernelContext& c, const LanePoints& p, const LaneArray& t, DistanceLanes& di,
                     DistanceLanes& dd) {
  // Inner polygon at time t: evaluate d_i⁰ at T_t⁻¹x, rotate the gradient back by R_t.
  alignas(64) Lanes qx, qy, qz, sn, cs;
  const double *px = p.x.v.data(), *py = p.y.v.data(), *pz = p.z.v.data(), *tt = t.v.data();
  if (c.rotation) {
    VFSD_LANES { sincos_lane(tt[l] * c.angle, sn[l], cs[l]); }
    VFSD_LANES {
      // Rodrigues with −φ: R(−φ)v = v cosφ − (â×v) sinφ + â(â·v)(1−cosφ).
      const double vx = px[l] - c.cx, vy = py[l] - c.cy, vz = pz[l] - c.cz;
      const double kx = c.ay * vz - c.az * vy, ky = c.az * vx - c.ax * vz, kz = c.ax * vy - c.ay * vx;
      const double ad = (c.ax * vx + c.ay * vy + c.az * vz) * (1.0 - cs[l]);
      qx[l] = vx * cs[l] - kx * sn[l] + c.ax * ad + c.cx;
      qy[l] = vy * cs[l] - ky * sn[l] + c.ay * ad + c.cy;
      qz[l] = vz * cs[l] - kz * sn[l] + c.az * ad + c.cz;
    }
  } else {
    VFSD_LANES {
      qx[l] = px[l] - tt[l] * c.ox;
      qy[l] = py[l] - tt[l] * c.oy;
      qz[l] = pz[l] - tt[l] * c.oz;
    }
  }
  if (c.code != KernelCode::Portable) {
    detail::PolygonLanes oi{di.d, di.gx, di.gy, di.gz}, oo{dd.d, dd.gx, dd.gy, dd.gz};
    const detail::PointLanes pq{qx, qy, qz}, pp{px, py, pz};
    if (c.code == KernelCode::SimdSingle || c.code == KernelCode::Avx512Single) {
      c.pair_single(c.finner, pq, oi, c.fouter, pp, oo);
    } else {
      c.pair_double(c.dinner, pq, oi, c.douter, pp, oo);
    }
  } else if (c.k == 2) {
    polygon_distance_lanes<2>(c.ipx, c.ipy, c.ipz, c.isx, c.isy, c.isz, c.iil, c.itol, c.ni, 2, qx, qy, qz, di);
    polygon_distance_lanes<2>(c.opx, c.opy, c.opz, c.osx, c.osy, c.osz, c.oil, c.otol, c.no, 2, px, py, pz, dd);
  } else {
    polygon_distance_lanes<0>(c.ipx, c.ipy, c.ipz, c.isx, c.isy, c.isz, c.iil, c.itol, c.ni, c.k, qx, qy, qz, di);
    polygon_distance_lanes<0>(c.opx, c.opy, c.opz, c.osx, c.osy, c.osz, c.oil, c.otol, c.no, c.k, px, py, pz, dd);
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
  const double *did = di.d, *dix = di.gx, *diy = di.gy, *diz = di.gz;
  const double *ddd = dd.d, *ddx = dd.gx, *ddy = dd.gy, *ddz = dd.gz;
  alignas(64) Lanes b, gbx, gby, gbz;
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

void FieldKernel::velocity(const LanePoints& p, const LaneArray& t, LanePoints& v, LaneArray* delta_inner,
                           LaneArray* delta_outer) const {
  velocity_lanes(state_->context, state_->params, state_->magnitude, p, t, v, delta_inner, delta_outer);
}

}  // namespace vfsd
