#include "scenario/paper_cylinder.h"

#include <cmath>
#include <sstream>

namespace vfsd {

std::vector<Eigen::Vector3d> ring_points(double z, int n, double radius) {
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < n; ++j) {
    const double a = 2.0 * M_PI * j / n;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
  return p;
}

namespace {

std::string vec_json(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << v.x() << "," << v.y() << "," << v.z() << "]";
  return os.str();
}

std::string points_json(const std::vector<Eigen::Vector3d>& points, double scale) {
  std::string out = "[";
  for (std::size_t i = 0; i < points.size(); ++i) out += (i ? "," : "") + vec_json(scale * points[i]);
  return out + "]";
}

}  // namespace

std::string paper_cylinder_json(const PaperCylinder& c) {
  const double s = c.scale;
  const auto& inner = c.inner_points.empty() ? ring_points(c.z_inner) : c.inner_points;
  const auto& outer = c.outer_points.empty() ? ring_points(c.z_outer) : c.outer_points;
  std::ostringstream os;
  os.precision(17);
  os << R"({"name":"cylinder","mesh":"builtin:cylinder?radius=)" << s << "&height=" << 4 * s
     << "&segments=" << c.segments << "&rings=" << c.rings << R"(","boundaries":{"k":2,"inner":{"points":)"
     << points_json(inner, s) << R"(,"threshold":)" << c.t_inner * s << R"(,"weight":)" << c.w_inner
     << R"(},"outer":{"points":)" << points_json(outer, s) << R"(,"threshold":)" << c.t_outer * s
     << R"(,"weight":)" << c.w_outer << R"(}},"handle":{"knob":)" << vec_json(s * c.knob) << R"(,"joint":)"
     << vec_json(s * c.joint) << R"(},"motion":)" << c.motion << R"(,"integration":)" << c.integration << "}";
  return os.str();
}

}  // namespace vfsd
