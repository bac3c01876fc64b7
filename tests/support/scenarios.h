#pragma once
// Scenario fixtures shared by the tests: the paper-style cylinder with two octagon rings.
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace vfsd::test {

struct CylinderCase {
  int segments = 32, rings = 40;       // builtin:cylinder resolution (R = 1, height 4)
  double z_inner = 3.4, z_outer = 0.6; // octagon ring heights
  double threshold = 0.1;
  std::string motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":90})";
  std::string integration = R"({"method":"dopri5","tolerance":1e-7})";
  double w_inner = 1.0, w_outer = 1.0;
};

inline std::string octagon_json(double z) {
  std::ostringstream os;
  os.precision(17);
  os << "[";
  for (int j = 0; j < 8; ++j) {
    const double a = 2.0 * M_PI * j / 8;
    os << (j ? "," : "") << "[" << std::cos(a) << "," << std::sin(a) << "," << z << "]";
  }
  os << "]";
  return os.str();
}

inline std::string cylinder_json(const CylinderCase& c) {
  std::ostringstream os;
  os.precision(17);
  os << R"({"name":"cylinder","mesh":"builtin:cylinder?segments=)" << c.segments << "&rings=" << c.rings << R"(",)"
     << R"("boundaries":{"k":2,"inner":{"points":)" << octagon_json(c.z_inner) << R"(,"threshold":)" << c.threshold
     << R"(,"weight":)" << c.w_inner << R"(},"outer":{"points":)" << octagon_json(c.z_outer) << R"(,"threshold":)"
     << c.threshold << R"(,"weight":)" << c.w_outer << R"(}},)"
     << R"("handle":{"knob":[0,0,4],"joint":[0,0,2]},"motion":)" << c.motion << R"(,"integration":)"
     << c.integration << "}";
  return os.str();
}

inline std::shared_ptr<Problem> cylinder_problem(const CylinderCase& c = {}) {
  return build_problem(parse_scenario(cylinder_json(c), ""));
}

}  // namespace vfsd::test
