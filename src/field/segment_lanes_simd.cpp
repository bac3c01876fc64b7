// The segment loop of the field kernel over Google Highway (segment_lanes_simd.h). foreach_target.h
// includes this file once per target; what follows HWY_ONCE is compiled once. Keep this translation
// unit small: every target costs one more compilation of it.
//
// Targets: Highway's default set less SSSE3 (a CPU with SSSE3 but no SSE4.1 is rare and gets EMU128).
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3
#endif

#include "field/segment_lanes_simd.h"

#include <cmath>
#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "field/segment_lanes_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace vfsd::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// kPairLanes coordinates of one polygon's points, moved to its origin and units (in double, rounded to
// T once, as the hand-written loop does).
template <class T>
struct Coordinates {
  alignas(64) T x[kPairLanes];
  alignas(64) T y[kPairLanes];
  alignas(64) T z[kPairLanes];
};

// Σ|r|⁻², Σ r/|r|⁴ and off (1 where the point is off the curve of every segment) per point.
template <class T>
struct Sums {
  alignas(64) T s2[kPairLanes];
  alignas(64) T ax[kPairLanes];
  alignas(64) T ay[kPairLanes];
  alignas(64) T az[kPairLanes];
  alignas(64) T off[kPairLanes];
};

template <class T>
HWY_INLINE void relative(const PointLanes& p, const SegmentRecords<T>& s, Coordinates<T>& c) {
  const double k = 1.0 / s.scale;
  for (int l = 0; l < kPairLanes; ++l) {
    c.x[l] = static_cast<T>((p.x[l] - s.ox) * k);
    c.y[l] = static_cast<T>((p.y[l] - s.oy) * k);
    c.z[l] = static_cast<T>((p.z[l] - s.oz) * k);
  }
}

// One segment's contribution at one vector of points (the operations of add_segment in
// segment_lanes_avx512.cpp, in the same order, so FMA targets give the same bits).
template <class D, class V, class M>
HWY_INLINE void add_segment(D d, const hn::TFromD<D>* HWY_RESTRICT r, V X, V Y, V Z, V& s2, V& ax, V& ay, V& az,
                            M& off) {
  using T = hn::TFromD<D>;
  const V sx = hn::Set(d, r[kSx]), sy = hn::Set(d, r[kSy]), sz = hn::Set(d, r[kSz]);
  const V xp = hn::Sub(X, hn::Set(d, r[kPx])), yp = hn::Sub(Y, hn::Set(d, r[kPy])), zp = hn::Sub(Z, hn::Set(d, r[kPz]));
  // τ = clamp((x − p)·s/|s|², 0, 1)
  const V t0 = hn::MulAdd(zp, hn::Set(d, r[kUz]), hn::MulAdd(yp, hn::Set(d, r[kUy]), hn::Mul(xp, hn::Set(d, r[kUx]))));
  const V tau = hn::Min(hn::Max(t0, hn::Zero(d)), hn::Set(d, T(1)));
  const V rx = hn::NegMulAdd(tau, sx, xp), ry = hn::NegMulAdd(tau, sy, yp), rz = hn::NegMulAdd(tau, sz, zp);
  const V r2 = hn::MulAdd(rz, rz, hn::MulAdd(ry, ry, hn::Mul(rx, rx)));
  off = hn::And(off, hn::Gt(r2, hn::Set(d, r[kTol2])));
  // 1/r², unmasked: on the curve it may be inf and the sums NaN; finish() discards those points.
  // A 12-bit reciprocal with one Newton step instead was slower on AVX2 (0.51 against 0.55 of the
  // AVX-512 float loop's evaluations/s per thread, issue 21), as on AVX-512 (issue 8).
  const V inv = hn::Div(hn::Set(d, T(1)), r2);
  const V inv2 = hn::Mul(inv, inv);
  s2 = hn::Add(s2, inv);
  ax = hn::MulAdd(rx, inv2, ax);
  ay = hn::MulAdd(ry, inv2, ay);
  az = hn::MulAdd(rz, inv2, az);
}

template <class D, class V, class M>
HWY_INLINE void store_sums(D d, size_t at, V s2, V ax, V ay, V az, M off, Sums<hn::TFromD<D>>& s) {
  using T = hn::TFromD<D>;
  hn::Store(s2, d, s.s2 + at);
  hn::Store(ax, d, s.ax + at);
  hn::Store(ay, d, s.ay + at);
  hn::Store(az, d, s.az + at);
  hn::Store(hn::IfThenElseZero(off, hn::Set(d, T(1))), d, s.off + at);
}

// Points [at, at + Lanes(d)) of both polygons: two independent chains per segment step.
template <class D, class T = hn::TFromD<D>>
HWY_NOINLINE void one_vector(D d, size_t at, const SegmentRecords<T>& a, const Coordinates<T>& pa, Sums<T>& sa,
                             const SegmentRecords<T>& b, const Coordinates<T>& pb, Sums<T>& sb) {
  using V = hn::Vec<D>;
  const V AX = hn::Load(d, pa.x + at), AY = hn::Load(d, pa.y + at), AZ = hn::Load(d, pa.z + at);
  const V BX = hn::Load(d, pb.x + at), BY = hn::Load(d, pb.y + at), BZ = hn::Load(d, pb.z + at);
  V as2 = hn::Zero(d), aax = as2, aay = as2, aaz = as2, bs2 = as2, bax = as2, bay = as2, baz = as2;
  auto aoff = hn::Eq(as2, as2), boff = aoff;
  const int common = a.n < b.n ? a.n : b.n;
  const T *ra = a.records, *rb = b.records;
  for (int j = 0; j < common; ++j, ra += kRecordStride, rb += kRecordStride) {
    add_segment(d, ra, AX, AY, AZ, as2, aax, aay, aaz, aoff);
    add_segment(d, rb, BX, BY, BZ, bs2, bax, bay, baz, boff);
  }
  for (int j = common; j < a.n; ++j, ra += kRecordStride) add_segment(d, ra, AX, AY, AZ, as2, aax, aay, aaz, aoff);
  for (int j = common; j < b.n; ++j, rb += kRecordStride) add_segment(d, rb, BX, BY, BZ, bs2, bax, bay, baz, boff);
  store_sums(d, at, as2, aax, aay, aaz, aoff, sa);
  store_sums(d, at, bs2, bax, bay, baz, boff, sb);
}

// Points [at, at + 2·Lanes(d)) of both polygons: four independent chains per segment step, which hide
// the latency of the short loops (8 to 50 segments) on vectors narrower than 16 lanes.
template <class D, class T = hn::TFromD<D>>
HWY_NOINLINE void two_vectors(D d, size_t at, const SegmentRecords<T>& a, const Coordinates<T>& pa, Sums<T>& sa,
                              const SegmentRecords<T>& b, const Coordinates<T>& pb, Sums<T>& sb) {
  using V = hn::Vec<D>;
  const size_t n = hn::Lanes(d), at1 = at + n;
  const V AX0 = hn::Load(d, pa.x + at), AY0 = hn::Load(d, pa.y + at), AZ0 = hn::Load(d, pa.z + at);
  const V AX1 = hn::Load(d, pa.x + at1), AY1 = hn::Load(d, pa.y + at1), AZ1 = hn::Load(d, pa.z + at1);
  const V BX0 = hn::Load(d, pb.x + at), BY0 = hn::Load(d, pb.y + at), BZ0 = hn::Load(d, pb.z + at);
  const V BX1 = hn::Load(d, pb.x + at1), BY1 = hn::Load(d, pb.y + at1), BZ1 = hn::Load(d, pb.z + at1);
  const V z = hn::Zero(d);
  V as0 = z, ax0 = z, ay0 = z, az0 = z, as1 = z, ax1 = z, ay1 = z, az1 = z;
  V bs0 = z, bx0 = z, by0 = z, bz0 = z, bs1 = z, bx1 = z, by1 = z, bz1 = z;
  auto ao0 = hn::Eq(z, z), ao1 = ao0, bo0 = ao0, bo1 = ao0;
  const int common = a.n < b.n ? a.n : b.n;
  const T *ra = a.records, *rb = b.records;
  for (int j = 0; j < common; ++j, ra += kRecordStride, rb += kRecordStride) {
    add_segment(d, ra, AX0, AY0, AZ0, as0, ax0, ay0, az0, ao0);
    add_segment(d, rb, BX0, BY0, BZ0, bs0, bx0, by0, bz0, bo0);
    add_segment(d, ra, AX1, AY1, AZ1, as1, ax1, ay1, az1, ao1);
    add_segment(d, rb, BX1, BY1, BZ1, bs1, bx1, by1, bz1, bo1);
  }
  for (int j = common; j < a.n; ++j, ra += kRecordStride) {
    add_segment(d, ra, AX0, AY0, AZ0, as0, ax0, ay0, az0, ao0);
    add_segment(d, ra, AX1, AY1, AZ1, as1, ax1, ay1, az1, ao1);
  }
  for (int j = common; j < b.n; ++j, rb += kRecordStride) {
    add_segment(d, rb, BX0, BY0, BZ0, bs0, bx0, by0, bz0, bo0);
    add_segment(d, rb, BX1, BY1, BZ1, bs1, bx1, by1, bz1, bo1);
  }
  store_sums(d, at, as0, ax0, ay0, az0, ao0, sa);
  store_sums(d, at1, as1, ax1, ay1, az1, ao1, sa);
  store_sums(d, at, bs0, bx0, by0, bz0, bo0, sb);
  store_sums(d, at1, bs1, bx1, by1, bz1, bo1, sb);
}

// d = scale·Σ^(−1/2) and ∇d = (Σ^(−1/2))³ Σ r/r⁴ in double; 0 and 0 on the curve.
template <class T>
HWY_INLINE void finish(const Sums<T>& s, PolygonLanes& out, double scale) {
  for (int l = 0; l < kPairLanes; ++l) {
    const double dist = 1.0 / std::sqrt(static_cast<double>(s.s2[l]));
    const double d3 = dist * dist * dist;
    const bool keep = s.off[l] != T(0);
    out.d[l] = keep ? dist * scale : 0.0;
    out.gx[l] = keep ? d3 * static_cast<double>(s.ax[l]) : 0.0;
    out.gy[l] = keep ? d3 * static_cast<double>(s.ay[l]) : 0.0;
    out.gz[l] = keep ? d3 * static_cast<double>(s.az[l]) : 0.0;
  }
}

// x86 targets below AVX-512 have 16 vector registers: four chains of 5 sums and 3 coordinates spill
// there (GCC 12 kept the shared broadcasts in registers and spilled them, 91 stack accesses in a
// 181-instruction loop on AVX2), so they run two chains.
#if HWY_ARCH_X86 && (HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4 || HWY_TARGET == HWY_SSSE3)
constexpr bool kFewRegisters = true;
#else
constexpr bool kFewRegisters = false;
#endif

template <class T>
void pair_distance(const SegmentRecords<T>& a, const PointLanes& pa, PolygonLanes& da, const SegmentRecords<T>& b,
                   const PointLanes& pb, PolygonLanes& db) {
  const hn::CappedTag<T, kPairLanes> d;  // at most kPairLanes lanes (SVE may have more)
  Coordinates<T> ca, cb;
  relative(pa, a, ca);
  relative(pb, b, cb);
  Sums<T> sa, sb;
  const size_t n = hn::Lanes(d);
  if (n >= static_cast<size_t>(kPairLanes) || kFewRegisters) {
    for (size_t at = 0; at < static_cast<size_t>(kPairLanes); at += n) one_vector(d, at, a, ca, sa, b, cb, sb);
  } else {
    for (size_t at = 0; at < static_cast<size_t>(kPairLanes); at += 2 * n) two_vectors(d, at, a, ca, sa, b, cb, sb);
  }
  finish(sa, da, a.scale);
  finish(sb, db, b.scale);
}

SimdSegmentLoop loops() { return {HWY_TARGET, &pair_distance<float>, &pair_distance<double>}; }

}  // namespace HWY_NAMESPACE
}  // namespace vfsd::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include <algorithm>

#include "field/simd_target.h"

namespace vfsd::detail {

const std::vector<SimdSegmentLoop>& simd_segment_loops() {
  static const std::vector<SimdSegmentLoop> all = [] {
    // The same per-target list HWY_EXPORT builds its dispatch table from (nullptr: not compiled).
    using Entry = SimdSegmentLoop (*)();
    const Entry entries[] = {HWY_CHOOSE_TARGET_LIST(loops), HWY_CHOOSE_FALLBACK(loops)};
    std::vector<SimdSegmentLoop> out;
    for (Entry e : entries) {
      if (e == nullptr) continue;
      const SimdSegmentLoop l = e();
      if (std::none_of(out.begin(), out.end(), [&](const SimdSegmentLoop& o) { return o.target == l.target; }))
        out.push_back(l);
    }
    std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.target < y.target; });
    return out;
  }();
  return all;
}

SimdSegmentLoop simd_segment_loop(std::string_view name) {
  std::vector<int64_t> bits;
  for (const auto& l : simd_segment_loops()) bits.push_back(l.target);
  const int64_t pick = simd_pick(bits, name);
  for (const auto& l : simd_segment_loops())
    if (l.target == pick) return l;
  return simd_segment_loops().back();  // unreachable: simd_pick returns one of bits
}

}  // namespace vfsd::detail


#endif  // HWY_ONCE
