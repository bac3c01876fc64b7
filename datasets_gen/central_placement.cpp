#include "datasets_gen/central_placement.h"

#include <algorithm>

#include "core/errors.h"
#include "datasets_gen/boundary_placement.h"
#include "datasets_gen/slicing.h"

namespace vfsd::datasets {

namespace {

Eigen::Vector3d barycentre(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  return c / static_cast<double>(pts.size());
}

// Newell's normal of the closed polygon (zero for a degenerate one).
Eigen::Vector3d newell_normal(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) n += pts[i].cross(pts[(i + 1) % pts.size()]);
  return n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : n;
}

}  // namespace

BoundarySpec place_central_boundary(const Mesh& mesh, const BoundarySpec& inner, const BoundarySpec& outer) {
  const Eigen::Vector3d ci = barycentre(inner.points), co = barycentre(outer.points);
  const Eigen::Vector3d axis = ci - co;  // towards the handle
  const double gap = axis.norm();
  VFSD_CHECK(gap > 1e-12 * std::max(1.0, bounding_box_diagonal(mesh.V)),
             "central boundary: the inner and outer polygons share their barycentre (", ci.x(), ", ", ci.y(), ", ",
             ci.z(), "): no halfway plane");
  // Plane normals oriented towards the handle; their mean is the halfway plane's normal (the axis where
  // they cancel or a polygon is degenerate).
  Eigen::Vector3d ni = newell_normal(inner.points), no = newell_normal(outer.points);
  if (ni.dot(axis) < 0.0) ni = -ni;
  if (no.dot(axis) < 0.0) no = -no;
  Eigen::Vector3d n = ni + no;
  if (n.norm() < 1e-6) n = axis;
  n.normalize();
  const Eigen::Vector3d point = 0.5 * (ci + co);
  const std::vector<SectionCurve> curves = slice_mesh(mesh, point, n);
  const std::vector<Eigen::Vector3d> loop = pick_loop(curves, point, gap, "central boundary");
  const int count = static_cast<int>(std::max(inner.points.size(), outer.points.size()));
  BoundarySpec c;
  c.points = resample_loop(loop, count);
  c.threshold = std::min(inner.threshold, outer.threshold);
  c.weight = 1.0;
  return c;
}

}  // namespace vfsd::datasets
