#pragma once
/// \file boundary_placement.h
/// Boundary polygons from plane sections: pick the section loop nearest a seed, resample it to N
/// points on the surface (corners kept), measure the loop, and choose the tube threshold from the
/// local edge length (2t > local edge length, with margin: docs/method.md §4f) while keeping it thin against the
/// loop (t ≤ ~0.15 × loop radius: docs/method.md §6.13). Eigen only.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "datasets_gen/slicing.h"
#include "mesh/mesh.h"

namespace vfsd::datasets {

/// The closed section loop nearest `seed` (distance = min(distance to the polyline, distance to the
/// loop's centroid), so a seed on the loop or at its centre both pick it). `what` starts every message.
/// \throw InvalidInput when the plane misses the mesh ("the slice misses the mesh"), when no section
///        component is closed, or when the nearest closed loop is farther than `max_seed_distance`.
std::vector<Eigen::Vector3d> pick_loop(const std::vector<SectionCurve>& curves, const Eigen::Vector3d& seed,
                                       double max_seed_distance, const std::string& what,
                                       double* seed_distance = nullptr);

/// Distance from x to the closed polyline `curve`.
double closed_polyline_distance(const std::vector<Eigen::Vector3d>& curve, const Eigen::Vector3d& x);

/// Resamples the closed polyline to `n` points lying on it. Corners (turning angle above `corner_deg`)
/// become points first when there are at most n of them; the rest are spread by arc length over the
/// corner-to-corner spans (largest remainder), so a box section keeps its corners.
/// \throw InvalidInput for n < 3 or a degenerate curve.
std::vector<Eigen::Vector3d> resample_loop(const std::vector<Eigen::Vector3d>& curve, int n, double corner_deg = 30.0);

/// Mean distance of the points from their barycentre (as tube_fatness).
double points_radius(const std::vector<Eigen::Vector3d>& points);

/// Largest chord sag: max over the polygon's segments of the distance of sample points to the curve.
double polygon_sag(const std::vector<Eigen::Vector3d>& polygon, const std::vector<Eigen::Vector3d>& curve);

/// Longest mesh edge incident to a vertex of an edge that crosses the plane on `curve` (the edges a
/// band around this loop must hold a vertex of). 0 if none crosses.
double local_edge_length(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                         const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal,
                         const std::vector<Eigen::Vector3d>& curve);

/// Flags the vertices within `radius` (true distance) of the closed polyline.
std::vector<char> vertices_near_curve(const Mesh& mesh, const std::vector<Eigen::Vector3d>& curve, double radius);

/// The rule for t.
struct ThresholdRule {
  double factor = 1.5;             ///< 2t = factor × local edge length (> 1: margin over the leak bound)
  double max_ratio = 0.15;         ///< t ≤ max_ratio × loop radius (docs/method.md §6.13)
  double min_ratio = 0.04;         ///< t ≥ min_ratio × loop radius on fine meshes (above the chord sag)
  std::optional<double> ratio;     ///< if set: t = ratio × loop radius exactly (checked against the rule)
};

struct ThresholdChoice {
  double threshold = 0.0;
  double edge_bound = 0.0;     ///< factor × edge / 2: the smallest t that holds a vertex on every crossing edge
  double thin_bound = 0.0;     ///< max_ratio × radius
  bool separating = false;     ///< threshold ≥ edge_bound
  bool thin = false;           ///< threshold ≤ thin_bound
};

/// t = ratio × radius when given, else max(edge_bound, min_ratio × radius). Not capped: the caller
/// refines the mesh when the choice is not both thin and separating. \throw InvalidInput for factor ≤ 1.
ThresholdChoice choose_threshold(double edge_length, double radius, const ThresholdRule& rule);

/// Knob: the vertex farthest along `normal` among those reached from the loop's crossing edges
/// through vertices strictly on the positive side of the plane (the handle part beyond the loop).
/// Returns -1 if none is reached.
int farthest_handle_vertex(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                           const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal,
                           const std::vector<Eigen::Vector3d>& curve);

}  // namespace vfsd::datasets
