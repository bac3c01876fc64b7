#pragma once
/// \file segment_lanes_avx512.h
/// The k = 2 polygon-distance loop of the field kernel written with AVX-512 intrinsics (issue 8), in
/// double or single precision. GCC 12 vectorises the portable loop in field_kernel.cpp with about 55
/// instructions per segment (the τ clamp becomes blends and scalar broadcasts); this one takes 22 and
/// evaluates the inner and outer polygons in one interleaved loop. Internal to the field kernel; callers
/// check avx512_available() first.

#include "field/segment_lanes.h"

namespace vfsd::detail {

/// Whether this CPU runs the AVX-512F/DQ code below (checked once).
bool avx512_available();

/// See PairDistanceFn (segment_lanes.h).
void polygon_pair_distance2_avx512(const SegmentRecords<double>& a, const PointLanes& pa, PolygonLanes& da,
                                   const SegmentRecords<double>& b, const PointLanes& pb, PolygonLanes& db);
void polygon_pair_distance2_avx512(const SegmentRecords<float>& a, const PointLanes& pa, PolygonLanes& da,
                                   const SegmentRecords<float>& b, const PointLanes& pb, PolygonLanes& db);

}  // namespace vfsd::detail
