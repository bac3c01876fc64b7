#pragma once
// Scenario fixtures shared by the tests: the paper-style cylinder with two octagon rings.
#include <memory>
#include <string>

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

}  // namespace vfsd::test
