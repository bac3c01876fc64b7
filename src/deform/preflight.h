#pragma once
/// \file preflight.h
/// Pre-flight check that the inner and outer tubes never touch during the motion (docs/method.md §5, §6.2):
/// where they touch, b is 0/0, v is singular, support vertices leak into the tubes and the
/// integration does not converge.

#include <Eigen/Core>
#include <string>

#include "field/polygon_distance.h"
#include "field/rigid_motion.h"

namespace vfsd {

/// The largest Euclidean distance from the polygon of a point of the tube {d ≤ t}, estimated by
/// marching rays perpendicular to every segment (and around every corner) out to the bound
/// n^(1/k)·t, then bisecting the last crossing; returned with a 2% safety margin.
double tube_radius(const PolygonDistance& polygon, double threshold);

/// Closest distance between two segments [p0,p1] and [q0,q1] (exact, handles parallel and
/// degenerate segments). \param[out] closest_p the closest point on the first segment.
double segment_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                const Eigen::Vector3d& q1, Eigen::Vector3d* closest_p = nullptr);

struct PreflightReport {
  bool ok = true;
  double inner_radius = 0.0;      ///< tube_radius of the inner tube
  double outer_radius = 0.0;      ///< tube_radius of the outer tube
  double min_gap = 0.0;           ///< smallest polygon–polygon distance over the motion
  double time_of_min_gap = 0.0;   ///< t at which it occurs
  Eigen::Vector3d where = Eigen::Vector3d::Zero();  ///< point on the moved inner polygon closest to the outer one
  int uniform_samples = 0;        ///< the uniform time samples t = k / (uniform_samples − 1)
  int time_samples = 0;           ///< polygon distances evaluated (uniform samples + bisections)
  std::string message;            ///< empty when ok; else one line saying where and when
};

/// The tube radii of both boundaries (motion-independent: compute once per problem).
struct TubeRadii {
  double inner = 0.0;
  double outer = 0.0;
};
TubeRadii tube_radii(const PolygonDistance& inner, double t_inner, const PolygonDistance& outer, double t_outer);

/// Requires dist(T_t(inner polygon), outer polygon) > r_i + r_o for every t ∈ [0,1]: samples t finely
/// enough that the inner polygon moves less than a quarter tube radius per sample (at most 4097 samples),
/// and bisects each interval whose gaps g_a, g_b do not show (g_a + g_b − travel·(b − a))/2 > r_i + r_o
/// (the gap is travel-Lipschitz in t), until it does; refuses where a sample is within r_i + r_o or an
/// interval cannot be cleared (its travel below 1e-6·(r_i + r_o), or 65,536 samples in all).
PreflightReport preflight_tubes(const PolygonDistance& inner, double t_inner, const PolygonDistance& outer,
                                double t_outer, const RigidMotion& motion);
/// Same with radii from tube_radii().
PreflightReport preflight_tubes(const PolygonDistance& inner, const PolygonDistance& outer, const TubeRadii& radii,
                                const RigidMotion& motion);

}  // namespace vfsd
