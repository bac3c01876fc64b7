#pragma once
/// \file paper_cylinder.h
/// The paper-style cylinder scenario that tests, benches and examples share: `builtin:cylinder`
/// (radius 1, height 4), an inner polygon ring around the knob end and an outer one near the base,
/// knob [0,0,4], joint [0,0,2], a 90° bend about x by default. One builder instead of a JSON string
/// assembled in every test (docs/design.md "Scenario file").

#include <Eigen/Core>
#include <string>
#include <vector>

namespace vfsd {

struct PaperCylinder {
  double scale = 1.0;                  ///< every length (mesh, polygons, thresholds, knob, joint) × scale
  int segments = 32, rings = 40;       ///< builtin:cylinder resolution
  double z_inner = 3.4, z_outer = 0.6; ///< heights of the default octagon rings (unscaled)
  double t_inner = 0.1, t_outer = 0.1; ///< tube thresholds (unscaled)
  double w_inner = 1.0, w_outer = 1.0; ///< the paper's user weights
  /// Polygon points (unscaled); empty (default): octagons of radius 1 at z_inner and z_outer.
  std::vector<Eigen::Vector3d> inner_points, outer_points;
  Eigen::Vector3d knob{0, 0, 4}, joint{0, 0, 2};  ///< unscaled
  /// The scenario's "motion" object as JSON; its lengths (translation offsets) are taken as written.
  std::string motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":90})";
  /// The scenario's "integration" object as JSON.
  std::string integration = R"({"method":"dopri5","tolerance":1e-7})";
};

/// `n` points evenly on the circle of `radius` about the z axis at height z, starting on +x.
std::vector<Eigen::Vector3d> ring_points(double z, int n = 8, double radius = 1.0);

/// The scenario as JSON text (parse with parse_scenario; 17 significant digits).
std::string paper_cylinder_json(const PaperCylinder& c = {});

}  // namespace vfsd
