#pragma once
// Scenario fixtures shared by the tests: the paper-style cylinder with two octagon rings.
#include <memory>
#include <string>
#include <vector>

#include "scenario/paper_cylinder.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace vfsd::test {

/// The fields the tests vary of the library's PaperCylinder (scenario/paper_cylinder.h).
struct CylinderCase {
  int segments = 32, rings = 40;       // builtin:cylinder resolution (R = 1, height 4)
  double z_inner = 3.4, z_outer = 0.6; // octagon ring heights
  double threshold = 0.1;
  std::string motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":90})";
  std::string integration = R"({"method":"dopri5","tolerance":1e-7})";
  double w_inner = 1.0, w_outer = 1.0;
};

inline std::string cylinder_json(const CylinderCase& c) {
  PaperCylinder p;
  p.segments = c.segments;
  p.rings = c.rings;
  p.z_inner = c.z_inner;
  p.z_outer = c.z_outer;
  p.t_inner = p.t_outer = c.threshold;
  p.w_inner = c.w_inner;
  p.w_outer = c.w_outer;
  p.motion = c.motion;
  p.integration = c.integration;
  return paper_cylinder_json(p);
}

inline std::shared_ptr<Problem> cylinder_problem(const CylinderCase& c = {}) {
  return build_problem(parse_scenario(cylinder_json(c), ""));
}

/// The problem moved by `offset`: mesh, polygons and the motion's centre (the regions do not change).
inline std::shared_ptr<Problem> translated(const Problem& P, const Eigen::Vector3d& offset) {
  auto Q = std::make_shared<Problem>(P);
  Q->rest.V.rowwise() += offset.transpose();
  const auto shift = [&](const PolygonDistance& poly) {
    std::vector<Eigen::Vector3d> pts = poly.points();
    for (auto& p : pts) p += offset;
    return PolygonDistance(pts, poly.k());
  };
  Q->boundaries.inner = shift(P.boundaries.inner);
  Q->boundaries.outer = shift(P.boundaries.outer);
  Q->motion.centre += offset;
  return Q;
}

}  // namespace vfsd::test
