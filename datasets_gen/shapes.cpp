#include "datasets_gen/shapes.h"

#include <cmath>
#include <sstream>

namespace vfsd::datasets {

BoxSettings paper_box_settings(double r) {
  BoxSettings s;
  s.size_x = 0.94;
  s.size_y = 1.08;
  s.size_z = 4.18;
  s.nx = std::max(1, static_cast<int>(std::lround(47 * r)));
  s.ny = std::max(1, static_cast<int>(std::lround(54 * r)));
  s.nz = std::max(1, static_cast<int>(std::lround(209 * r)));
  return s;
}

CombSettings comb_settings(int resolution) {
  CombSettings s;
  s.resolution = resolution;
  return s;
}

CylinderSettings leg_settings(int segments) {
  CylinderSettings s;
  s.radius = 1.0;
  s.height = 8.0;
  s.segments = segments;
  s.rings = std::max(1, static_cast<int>(std::lround(s.height / (2.0 * M_PI * s.radius / segments))));
  return s;
}

CapsuleSettings finger_settings(int segments) {
  CapsuleSettings s;
  s.radius = 0.5;
  s.length = 3.0;
  s.segments = segments;
  return s;
}

namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}
}  // namespace

std::string builtin_spec(const BoxSettings& s) {
  return "builtin:box?size_x=" + fmt(s.size_x) + "&size_y=" + fmt(s.size_y) + "&size_z=" + fmt(s.size_z) +
         "&nx=" + std::to_string(s.nx) + "&ny=" + std::to_string(s.ny) + "&nz=" + std::to_string(s.nz);
}
std::string builtin_spec(const CombSettings& s) {
  return "builtin:comb?length=" + fmt(s.length) + "&spine_height=" + fmt(s.spine_height) + "&thickness=" +
         fmt(s.thickness) + "&tooth_length=" + fmt(s.tooth_length) + "&tooth_width=" + fmt(s.tooth_width) +
         "&tooth_gap=" + fmt(s.tooth_gap) + "&margin=" + fmt(s.margin) + "&resolution=" + std::to_string(s.resolution);
}
std::string builtin_spec(const CylinderSettings& s) {
  return "builtin:cylinder?radius=" + fmt(s.radius) + "&height=" + fmt(s.height) + "&segments=" +
         std::to_string(s.segments) + "&rings=" + std::to_string(s.rings) + "&cap_rings=" + std::to_string(s.cap_rings);
}
std::string builtin_spec(const CapsuleSettings& s) {
  return "builtin:capsule?radius=" + fmt(s.radius) + "&length=" + fmt(s.length) + "&segments=" + std::to_string(s.segments);
}

std::vector<NamedShape> paper_shapes(double scale) {
  std::vector<NamedShape> out;
  const BoxSettings box = paper_box_settings(scale);
  out.push_back({"paper_box", builtin_spec(box), make_box(box)});
  const CombSettings comb = comb_settings(std::max(1, static_cast<int>(std::lround(40 * scale))));
  out.push_back({"comb", builtin_spec(comb), make_comb(comb)});
  const CylinderSettings leg = leg_settings(std::max(3, static_cast<int>(std::lround(140 * scale))));
  out.push_back({"leg", builtin_spec(leg), make_cylinder(leg)});
  const CapsuleSettings finger = finger_settings(std::max(3, static_cast<int>(std::lround(44 * scale))));
  out.push_back({"finger", builtin_spec(finger), make_capsule(finger)});
  return out;
}

}  // namespace vfsd::datasets
