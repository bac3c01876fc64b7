// CGAL translation unit 2 of 2 (Polygon_mesh_slicer, AABB distances).
#include "datasets_gen/slicing.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_slicer.h>

#include <cmath>

#include "core/errors.h"
#include "datasets_gen/cgal_convert.h"

namespace vfsd::datasets {

using cgal::Kernel;
using cgal::Point;
using cgal::SurfaceMesh;

std::vector<SectionCurve> slice_mesh(const Mesh& mesh, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  VFSD_CHECK(normal.allFinite() && normal.norm() > 0, "slice: plane normal must be non-zero and finite");
  VFSD_CHECK(point.allFinite(), "slice: plane point must be finite");
  auto sm = cgal::to_surface_mesh(mesh);
  VFSD_CHECK(sm.has_value(), "slice: the mesh is not manifold");
  const Eigen::Vector3d n = normal.normalized();
  const Kernel::Plane_3 plane(n.x(), n.y(), n.z(), -n.dot(point));
  CGAL::Polygon_mesh_slicer<SurfaceMesh, Kernel> slicer(*sm);
  std::vector<std::vector<Point>> polylines;
  slicer(plane, std::back_inserter(polylines));
  const double eps = 1e-12 * std::max(1.0, bounding_box_diagonal(mesh.V));
  std::vector<SectionCurve> out;
  for (const auto& pl : polylines) {
    SectionCurve c;
    for (const auto& p : pl) {
      const Eigen::Vector3d x(p.x(), p.y(), p.z());
      if (!c.points.empty() && (c.points.back() - x).norm() <= eps) continue;  // repeated points at vertices
      c.points.push_back(x);
    }
    if (c.points.size() >= 2 && (c.points.front() - c.points.back()).norm() <= eps) {
      c.points.pop_back();
      c.closed = true;
    }
    if (!c.points.empty()) out.push_back(std::move(c));
  }
  return out;
}

double max_distance_to_surface(const Mesh& mesh, const std::vector<Eigen::Vector3d>& points) {
  auto sm = cgal::to_surface_mesh(mesh);
  VFSD_CHECK(sm.has_value(), "distance to surface: the mesh is not manifold");
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  Tree tree(faces(*sm).first, faces(*sm).second, *sm);
  tree.accelerate_distance_queries();
  double worst = 0.0;
  for (const auto& x : points) worst = std::max(worst, std::sqrt(tree.squared_distance(Point(x.x(), x.y(), x.z()))));
  return worst;
}

}  // namespace vfsd::datasets
