#include "deform/tube_fatness.h"

#include <limits>
#include <sstream>

namespace vfsd {

double loop_radius(const PolygonDistance& polygon) {
  const auto& pts = polygon.points();
  if (pts.empty()) return 0.0;
  const Eigen::Vector3d c = polygon.barycenter();
  double sum = 0.0;
  for (const auto& p : pts) sum += (p - c).norm();
  return sum / static_cast<double>(pts.size());
}

double tube_fatness(const PolygonDistance& polygon, double threshold) {
  const double r = loop_radius(polygon);
  if (!(r > 0.0)) return std::numeric_limits<double>::infinity();
  return threshold / r;
}

std::string fat_tube_warning(const PolygonDistance& inner, double t_inner, const PolygonDistance& outer,
                             double t_outer) {
  std::ostringstream os;
  os.precision(4);
  const auto one = [&](const char* which, const PolygonDistance& p, double t) {
    const double ratio = tube_fatness(p, t);
    if (!(ratio > kFatTubeRatio)) return;
    if (os.tellp() > 0) os << "; ";
    os << which << " tube is fat: threshold " << t << " = " << ratio << " x loop radius " << loop_radius(p)
       << " (> " << kFatTubeRatio << ", docs/method.md §6.13: fat tubes fold coarse meshes; refine the mesh near the "
       << "boundary rather than raise t)";
  };
  one("inner", inner, t_inner);
  one("outer", outer, t_outer);
  return os.str();
}

}  // namespace vfsd
