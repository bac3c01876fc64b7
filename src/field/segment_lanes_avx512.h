#pragma once
/// \file segment_lanes_avx512.h
/// The k = 2 polygon-distance loop of the field kernel written with AVX-512 intrinsics (issue 8).
/// GCC 12 vectorises the portable loop in field_kernel.cpp with about 55 instructions per segment
/// (the τ clamp becomes blends and scalar broadcasts); this one takes 25 and evaluates the inner and outer
/// polygons in one interleaved loop. Internal to the field kernel; callers check avx512_available() first.

namespace vfsd::detail {

/// One polygon's segments in structure-of-arrays form (see FieldKernel::Segments).
struct SegmentArrays {
  const double *px, *py, *pz, *sx, *sy, *sz, *inv_len2, *tol2;
  int n;
};

/// Whether this CPU runs the AVX-512F/DQ code below (checked once).
bool avx512_available();

/// One polygon's segments in single precision, relative to an origin near the polygon (its first point),
/// so float resolves positions relative to the polygon's size, not to the coordinates' magnitude.
struct SegmentArraysF32 {
  const float *px, *py, *pz, *sx, *sy, *sz;
  const float *ux, *uy, *uz;  // ŝ = s/|s|² (0 for a degenerate segment)
  const float *tol2;
  double ox, oy, oz;
  int n;
};

/// `lanes` points, each coordinate a 64-byte aligned array.
struct PointLanes {
  const double *x, *y, *z;
};

/// The distance and its gradient at `lanes` points (64-byte aligned arrays).
struct PolygonLanes {
  double *d, *gx, *gy, *gz;
};

/// For two polygons a and b, each at its own `lanes` points (8 or 16): d = (Σ|r_j|⁻²)^(−1/2) and ∇d = d³ Σ r_j/|r_j|⁴,
/// with d = 0 and ∇d = 0 on the polygon (some |r_j|² ≤ tol2_j).
void polygon_pair_distance2_avx512(int lanes, const SegmentArrays& a, const PointLanes& pa, PolygonLanes& da,
                                   const SegmentArrays& b, const PointLanes& pb, PolygonLanes& db);

/// The same sums for 16 points per polygon in single precision (16 float lanes per vector): the points are
/// moved to the polygon's origin in double and rounded to float once per call; the segment loop runs in
/// float and d, ∇d are formed from the float sums in double. Relative error about 1e-6 near the polygon.
void polygon_pair_distance2_avx512_f32(const SegmentArraysF32& a, const PointLanes& pa, PolygonLanes& da,
                                       const SegmentArraysF32& b, const PointLanes& pb, PolygonLanes& db);

}  // namespace vfsd::detail
