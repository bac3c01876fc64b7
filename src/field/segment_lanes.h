#pragma once
/// \file segment_lanes.h
/// The data of the k = 2 polygon-distance loop of the field kernel (issue 8), shared by its Highway code
/// (segment_lanes_simd.h, every SIMD target) and the hand-written AVX-512 code (segment_lanes_avx512.h).
/// Internal to the field kernel.

namespace vfsd::detail {

/// Points per call (both precisions).
constexpr int kPairLanes = 16;

/// Values per segment record (SegmentRecords; 64 bytes in float). One pointer per
/// polygon keeps the interleaved two-polygon loop within the x86-64 registers (with ten arrays per
/// polygon GCC 12 reloaded spilled pointers about ten times per segment pair; issue 8).
constexpr int kRecordStride = 16;

/// The fields of a segment record, in units of the polygon's `scale`.
enum RecordField : int {
  kPx, kPy, kPz,  ///< (p − o) / scale
  kSx, kSy, kSz,  ///< s / scale, s = q − p
  kUx, kUy, kUz,  ///< ŝ·scale, ŝ = s/|s|² (0 for a degenerate segment)
  kTol2,          ///< squared on-curve tolerance / scale²
};

/// One polygon's segments in precision T (double or float) as n records of kRecordStride values (see
/// RecordField), relative to an origin o near the polygon (its first point) and in units of `scale` (1 in
/// double; the polygon's extent in float), so float resolves positions relative to the polygon's size
/// and keeps |r|⁻⁴ in its range for any polygon size.
template <class T>
struct SegmentRecords {
  const T* records;  ///< n × kRecordStride values
  double ox, oy, oz;
  double scale;
  int n;
};

/// kPairLanes points, each coordinate a 64-byte aligned array.
struct PointLanes {
  const double *x, *y, *z;
};

/// The distance and its gradient at kPairLanes points (64-byte aligned arrays).
struct PolygonLanes {
  double *d, *gx, *gy, *gz;
};

/// For two polygons a and b, each at its own kPairLanes points: d = (Σ|r_j|⁻²)^(−1/2) and
/// ∇d = d³ Σ r_j/|r_j|⁴, with d = 0 and ∇d = 0 on the polygon (some |r_j|² ≤ tol2_j). The points are moved
/// to the polygon's origin and units in double (and rounded to float once, for T = float); the segment
/// loop runs in T; d and ∇d are formed from the sums in double. In float, positions carry a rounding of
/// about 6e-8 of the polygon's extent, so d is accurate to about 1e-7 of the extent.
template <class T>
using PairDistanceFn = void (*)(const SegmentRecords<T>& a, const PointLanes& pa, PolygonLanes& da,
                                const SegmentRecords<T>& b, const PointLanes& pb, PolygonLanes& db);

}  // namespace vfsd::detail
