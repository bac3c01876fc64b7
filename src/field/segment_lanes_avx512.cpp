#include "field/segment_lanes_avx512.h"

#include <stdexcept>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define VFSD_HAVE_AVX512_PATH 1
#else
#define VFSD_HAVE_AVX512_PATH 0
#endif

namespace vfsd::detail {

#if VFSD_HAVE_AVX512_PATH

bool avx512_available() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  }();
  return yes;
}

namespace {

#define VFSD_AVX512_INLINE __attribute__((target("avx512f,avx512dq"), always_inline)) inline

// GCC 12 warns that _mm512_undefined_pd() is uninitialised inside the unmasked min/max/sqrt/cvt/insert
// intrinsics (GCC PR 105593); the zero-masked forms with a full mask are the same instructions.
VFSD_AVX512_INLINE __m512d max_pd(__m512d a, __m512d b) { return _mm512_maskz_max_pd(0xFF, a, b); }
VFSD_AVX512_INLINE __m512d min_pd(__m512d a, __m512d b) { return _mm512_maskz_min_pd(0xFF, a, b); }
VFSD_AVX512_INLINE __m512d sqrt_pd(__m512d a) { return _mm512_maskz_sqrt_pd(0xFF, a); }
VFSD_AVX512_INLINE __m256 narrow(__m512d a) { return _mm512_maskz_cvtpd_ps(0xFF, a); }
VFSD_AVX512_INLINE __m512d widen_lo(__m512 a) { return _mm512_maskz_cvtps_pd(0xFF, _mm512_maskz_extractf32x8_ps(0xFF, a, 0)); }
VFSD_AVX512_INLINE __m512d widen_hi(__m512 a) { return _mm512_maskz_cvtps_pd(0xFF, _mm512_maskz_extractf32x8_ps(0xFF, a, 1)); }

// Σ|r|⁻², Σ r/|r|⁴ and the on-curve mask of one polygon at 8 points, accumulated segment by segment.
struct Sums {
  __m512d s2, ax, ay, az;
  __mmask8 on;
};

VFSD_AVX512_INLINE void add_segment(const SegmentArrays& s, int j, __m512d X, __m512d Y, __m512d Z, Sums& a) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __m512d sx = _mm512_set1_pd(s.sx[j]), sy = _mm512_set1_pd(s.sy[j]), sz = _mm512_set1_pd(s.sz[j]);
  const __m512d xp = _mm512_sub_pd(X, _mm512_set1_pd(s.px[j]));
  const __m512d yp = _mm512_sub_pd(Y, _mm512_set1_pd(s.py[j]));
  const __m512d zp = _mm512_sub_pd(Z, _mm512_set1_pd(s.pz[j]));
  // τ = clamp((x − p)·s / |s|², 0, 1); degenerate segments have inv_len2 = 0, so τ = 0.
  __m512d tau = _mm512_fmadd_pd(zp, sz, _mm512_fmadd_pd(yp, sy, _mm512_mul_pd(xp, sx)));
  tau = min_pd(max_pd(_mm512_mul_pd(tau, _mm512_set1_pd(s.inv_len2[j])), zero), one);
  const __m512d rx = _mm512_fnmadd_pd(tau, sx, xp), ry = _mm512_fnmadd_pd(tau, sy, yp),
                rz = _mm512_fnmadd_pd(tau, sz, zp);
  const __m512d r2 = _mm512_fmadd_pd(rz, rz, _mm512_fmadd_pd(ry, ry, _mm512_mul_pd(rx, rx)));
  const __mmask8 off = _mm512_cmp_pd_mask(r2, _mm512_set1_pd(s.tol2[j]), _CMP_GT_OQ);
  a.on |= static_cast<__mmask8>(~off);
  // 1/r² on the lanes off the curve (1 elsewhere, never used). vdivpd measured faster here than a
  // 14-bit reciprocal with two Newton steps (3.9 against 4.8 ns per segment and 8 lanes).
  const __m512d inv = _mm512_div_pd(one, _mm512_mask_mov_pd(one, off, r2));
  const __m512d inv2 = _mm512_mul_pd(inv, inv);
  a.s2 = _mm512_add_pd(a.s2, inv);
  a.ax = _mm512_fmadd_pd(rx, inv2, a.ax);
  a.ay = _mm512_fmadd_pd(ry, inv2, a.ay);
  a.az = _mm512_fmadd_pd(rz, inv2, a.az);
}

VFSD_AVX512_INLINE void finish(const Sums& a, PolygonLanes& out, int offset) {
  const __m512d dist = _mm512_div_pd(_mm512_set1_pd(1.0), sqrt_pd(a.s2));
  const __m512d d3 = _mm512_mul_pd(dist, _mm512_mul_pd(dist, dist));
  const __mmask8 keep = static_cast<__mmask8>(~a.on);
  _mm512_store_pd(out.d + offset, _mm512_maskz_mov_pd(keep, dist));
  _mm512_store_pd(out.gx + offset, _mm512_maskz_mul_pd(keep, d3, a.ax));
  _mm512_store_pd(out.gy + offset, _mm512_maskz_mul_pd(keep, d3, a.ay));
  _mm512_store_pd(out.gz + offset, _mm512_maskz_mul_pd(keep, d3, a.az));
}

#undef VFSD_AVX512_INLINE

// V vectors of 8 lanes per polygon and both polygons interleaved: 2V independent dependency chains per
// segment step, which hides the latency that short loops (8 to 50 segments) are otherwise bound by.
template <int V>
__attribute__((target("avx512f,avx512dq"))) void pair_distance(const SegmentArrays& a, const PointLanes& pa,
                                                              PolygonLanes& da, const SegmentArrays& b,
                                                              const PointLanes& pb, PolygonLanes& db) {
  __m512d AX[V], AY[V], AZ[V], BX[V], BY[V], BZ[V];
  Sums sa[V], sb[V];
  for (int v = 0; v < V; ++v) {
    AX[v] = _mm512_load_pd(pa.x + 8 * v), AY[v] = _mm512_load_pd(pa.y + 8 * v), AZ[v] = _mm512_load_pd(pa.z + 8 * v);
    BX[v] = _mm512_load_pd(pb.x + 8 * v), BY[v] = _mm512_load_pd(pb.y + 8 * v), BZ[v] = _mm512_load_pd(pb.z + 8 * v);
    const __m512d zero = _mm512_setzero_pd();
    sa[v] = sb[v] = Sums{zero, zero, zero, zero, 0};
  }
  const int common = a.n < b.n ? a.n : b.n;
  for (int j = 0; j < common; ++j)
    for (int v = 0; v < V; ++v) {
      add_segment(a, j, AX[v], AY[v], AZ[v], sa[v]);
      add_segment(b, j, BX[v], BY[v], BZ[v], sb[v]);
    }
  for (int j = common; j < a.n; ++j)
    for (int v = 0; v < V; ++v) add_segment(a, j, AX[v], AY[v], AZ[v], sa[v]);
  for (int j = common; j < b.n; ++j)
    for (int v = 0; v < V; ++v) add_segment(b, j, BX[v], BY[v], BZ[v], sb[v]);
  for (int v = 0; v < V; ++v) {
    finish(sa[v], da, 8 * v);
    finish(sb[v], db, 8 * v);
  }
}

// Single precision: Σ|r|⁻², Σ r/|r|⁴ and the on-curve mask of one polygon at 16 points.
struct SumsF32 {
  __m512 s2, ax, ay, az;
  __mmask16 on;
};

#define VFSD_AVX512_INLINE __attribute__((target("avx512f,avx512dq"), always_inline)) inline

VFSD_AVX512_INLINE void add_segment_f32(const SegmentArraysF32& s, int j, __m512 X, __m512 Y, __m512 Z, SumsF32& a) {
  const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
  const __m512 sx = _mm512_set1_ps(s.sx[j]), sy = _mm512_set1_ps(s.sy[j]), sz = _mm512_set1_ps(s.sz[j]);
  const __m512 xp = _mm512_sub_ps(X, _mm512_set1_ps(s.px[j]));
  const __m512 yp = _mm512_sub_ps(Y, _mm512_set1_ps(s.py[j]));
  const __m512 zp = _mm512_sub_ps(Z, _mm512_set1_ps(s.pz[j]));
  // τ = clamp((x − p)·ŝ, 0, 1) with ŝ = s/|s|² precomputed (0 for degenerate segments).
  __m512 tau = _mm512_fmadd_ps(zp, _mm512_set1_ps(s.uz[j]),
                               _mm512_fmadd_ps(yp, _mm512_set1_ps(s.uy[j]), _mm512_mul_ps(xp, _mm512_set1_ps(s.ux[j]))));
  tau = _mm512_maskz_min_ps(0xFFFF, _mm512_maskz_max_ps(0xFFFF, tau, zero), one);  // zero-masked: see max_pd
  const __m512 rx = _mm512_fnmadd_ps(tau, sx, xp), ry = _mm512_fnmadd_ps(tau, sy, yp), rz = _mm512_fnmadd_ps(tau, sz, zp);
  const __m512 r2 = _mm512_fmadd_ps(rz, rz, _mm512_fmadd_ps(ry, ry, _mm512_mul_ps(rx, rx)));
  const __mmask16 off = _mm512_cmp_ps_mask(r2, _mm512_set1_ps(s.tol2[j]), _CMP_GT_OQ);
  a.on |= static_cast<__mmask16>(~off);
  const __m512 inv = _mm512_mask_div_ps(one, off, one, r2);  // 1/r² off the curve, 1 on it (never used)
  const __m512 inv2 = _mm512_mul_ps(inv, inv);
  a.s2 = _mm512_add_ps(a.s2, inv);
  a.ax = _mm512_fmadd_ps(rx, inv2, a.ax);
  a.ay = _mm512_fmadd_ps(ry, inv2, a.ay);
  a.az = _mm512_fmadd_ps(rz, inv2, a.az);
}

// 16 double coordinates minus the polygon origin, rounded to one float vector.
VFSD_AVX512_INLINE __m512 relative_f32(const double* c, double origin) {
  const __m512d o = _mm512_set1_pd(origin);
  const __m256 lo = narrow(_mm512_sub_pd(_mm512_load_pd(c), o));
  const __m256 hi = narrow(_mm512_sub_pd(_mm512_load_pd(c + 8), o));
  return _mm512_maskz_insertf32x8(0xFFFF, _mm512_maskz_insertf32x8(0xFFFF, _mm512_setzero_ps(), lo, 0), hi, 1);
}

// Widens the float sums to two double Sums (lanes 0–7 and 8–15) and stores d, ∇d as finish() does.
VFSD_AVX512_INLINE void finish_f32(const SumsF32& a, PolygonLanes& out) {
  const Sums lo{widen_lo(a.s2), widen_lo(a.ax), widen_lo(a.ay), widen_lo(a.az), static_cast<__mmask8>(a.on)};
  const Sums hi{widen_hi(a.s2), widen_hi(a.ax), widen_hi(a.ay), widen_hi(a.az), static_cast<__mmask8>(a.on >> 8)};
  finish(lo, out, 0);
  finish(hi, out, 8);
}

#undef VFSD_AVX512_INLINE

}  // namespace

__attribute__((target("avx512f,avx512dq"))) void polygon_pair_distance2_avx512_f32(
    const SegmentArraysF32& a, const PointLanes& pa, PolygonLanes& da, const SegmentArraysF32& b,
    const PointLanes& pb, PolygonLanes& db) {
  const __m512 AX = relative_f32(pa.x, a.ox), AY = relative_f32(pa.y, a.oy), AZ = relative_f32(pa.z, a.oz);
  const __m512 BX = relative_f32(pb.x, b.ox), BY = relative_f32(pb.y, b.oy), BZ = relative_f32(pb.z, b.oz);
  const __m512 zero = _mm512_setzero_ps();
  SumsF32 sa{zero, zero, zero, zero, 0}, sb{zero, zero, zero, zero, 0};
  const int common = a.n < b.n ? a.n : b.n;
  for (int j = 0; j < common; ++j) {
    add_segment_f32(a, j, AX, AY, AZ, sa);
    add_segment_f32(b, j, BX, BY, BZ, sb);
  }
  for (int j = common; j < a.n; ++j) add_segment_f32(a, j, AX, AY, AZ, sa);
  for (int j = common; j < b.n; ++j) add_segment_f32(b, j, BX, BY, BZ, sb);
  finish_f32(sa, da);
  finish_f32(sb, db);
}

void polygon_pair_distance2_avx512(int lanes, const SegmentArrays& a, const PointLanes& pa, PolygonLanes& da,
                                   const SegmentArrays& b, const PointLanes& pb, PolygonLanes& db) {
  switch (lanes) {
    case 8: return pair_distance<1>(a, pa, da, b, pb, db);
    case 16: return pair_distance<2>(a, pa, da, b, pb, db);
    default: throw std::logic_error("polygon_pair_distance2_avx512: lanes must be 8 or 16");
  }
}

#else

bool avx512_available() { return false; }
void polygon_pair_distance2_avx512(int, const SegmentArrays&, const PointLanes&, PolygonLanes&, const SegmentArrays&,
                                   const PointLanes&, PolygonLanes&) {
  throw std::logic_error("polygon_pair_distance2_avx512: not compiled for this target (check avx512_available())");
}
void polygon_pair_distance2_avx512_f32(const SegmentArraysF32&, const PointLanes&, PolygonLanes&,
                                       const SegmentArraysF32&, const PointLanes&, PolygonLanes&) {
  throw std::logic_error("polygon_pair_distance2_avx512_f32: not compiled for this target (check avx512_available())");
}

#endif

}  // namespace vfsd::detail
