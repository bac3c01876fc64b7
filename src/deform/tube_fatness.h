#pragma once
/// \file tube_fatness.h
/// How fat a boundary tube is against its loop (docs/method.md §6.13): with k = 2 the approximate distance
/// underestimates far from the curve, so a threshold that is large against the loop's size fills the
/// cross-section and folds coarse meshes. Thresholds up to about 0.15 × the loop radius were safe in
/// tests of a reference implementation; about 0.2–0.3 × folded the support.

#include <string>

#include "field/polygon_distance.h"

namespace vfsd {

/// Ratio above which `vfsd deform` warns (threshold / loop radius).
inline constexpr double kFatTubeRatio = 0.15;

/// Mean distance of the polygon points from their barycentre.
double loop_radius(const PolygonDistance& polygon);

/// threshold / loop_radius(polygon); +infinity for a degenerate loop (radius 0).
double tube_fatness(const PolygonDistance& polygon, double threshold);

/// One line naming each fat tube (ratio > kFatTubeRatio) with its ratio, e.g. "inner tube is fat:
/// threshold 0.3 = 0.25 x loop radius 1.2 (> 0.15; docs/method.md §6.13: may fold the mesh; refine the mesh near
/// the boundary rather than raise t)"; empty when both are thin.
std::string fat_tube_warning(const PolygonDistance& inner, double t_inner, const PolygonDistance& outer,
                             double t_outer);

}  // namespace vfsd
