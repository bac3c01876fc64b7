// CGAL translation unit 1 of 2 (PMP checks, subdivision, refinement).
#include "datasets_gen/mesh_checks.h"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/subdivision_method_3.h>

#include <Eigen/Geometry>
#include <iterator>
#include <queue>

#include "core/errors.h"
#include "datasets_gen/cgal_convert.h"
#include "mesh/validate.h"

namespace vfsd::datasets {

namespace PMP = CGAL::Polygon_mesh_processing;
using cgal::SurfaceMesh;

namespace {
bool flux_outward(const Mesh& m) {
  const Eigen::Vector3d c = m.V.colwise().mean().transpose();
  double flux = 0.0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), d = m.V.row(m.F(f, 2));
    const Eigen::Vector3d n2 = (b - a).cross(d - a);  // 2·area·n
    flux += n2.dot((a + b + d) / 3.0 - c);
  }
  return flux > 0.0;
}

struct CountingOutput {
  long* count;
  CountingOutput& operator*() { return *this; }
  CountingOutput& operator++() { return *this; }
  CountingOutput operator++(int) { return *this; }
  template <class T>
  CountingOutput& operator=(const T&) {
    ++*count;
    return *this;
  }
};
}  // namespace

MeshCheck check_mesh(const Mesh& mesh) {
  const MeshReport r = analyze_mesh(mesh);
  MeshCheck c;
  c.vertices = r.vertices;
  c.faces = r.faces;
  c.components = r.components;
  c.boundary_edges = r.boundary_edges;
  c.closed = r.closed();
  c.manifold = r.manifold();
  auto sm = cgal::to_surface_mesh(mesh);
  if (!c.manifold || !sm) {
    c.manifold = false;
    c.self_intersection_pairs = -1;
    return c;
  }
  if (c.closed) {
    c.outward = PMP::is_outward_oriented(*sm);
    c.outward_method = "PMP::is_outward_oriented";
  } else {
    c.outward = flux_outward(mesh);
    c.outward_method = "flux heuristic (open mesh)";
  }
  c.self_intersecting = PMP::does_self_intersect(*sm);
  if (c.self_intersecting) {
    long n = 0;
    PMP::self_intersections(*sm, CountingOutput{&n});
    c.self_intersection_pairs = n;
  }
  return c;
}

bool fix_orientation(Mesh& mesh, const MeshCheck& check) {
  if (!check.outward.has_value() || *check.outward) return false;
  mesh.F.col(1).swap(mesh.F.col(2));
  return true;
}

Mesh loop_subdivide(const Mesh& mesh, int iterations) {
  VFSD_CHECK(iterations >= 0, "loop_subdivide: iterations must be >= 0, got ", iterations);
  auto sm = cgal::to_surface_mesh(mesh);
  VFSD_CHECK(sm.has_value(), "loop_subdivide: the mesh is not manifold");
  if (iterations > 0) CGAL::Subdivision_method_3::Loop_subdivision(*sm, CGAL::parameters::number_of_iterations(iterations));
  return cgal::from_surface_mesh(*sm);
}

Mesh split_long_edges_near(const Mesh& mesh, const std::vector<char>& near, double max_length) {
  VFSD_CHECK(static_cast<int>(near.size()) == mesh.num_vertices(), "split_long_edges_near: flag count ",
             near.size(), " != ", mesh.num_vertices(), " vertices");
  VFSD_CHECK(max_length > 0, "split_long_edges_near: max_length must be > 0, got ", max_length);
  auto sm = cgal::to_surface_mesh(mesh);
  VFSD_CHECK(sm.has_value(), "split_long_edges_near: the mesh is not manifold");
  std::vector<SurfaceMesh::Edge_index> edges;
  for (auto e : sm->edges()) {
    const auto a = sm->source(sm->halfedge(e)), b = sm->target(sm->halfedge(e));
    if (near[a.idx()] || near[b.idx()]) edges.push_back(e);
  }
  PMP::split_long_edges(edges, max_length, *sm);
  return cgal::from_surface_mesh(*sm);
}

Mesh split_longest_edges(const Mesh& mesh, int target_vertices) {
  VFSD_CHECK(target_vertices >= 1, "split_longest_edges: target_vertices must be >= 1, got ", target_vertices);
  auto sm = cgal::to_surface_mesh(mesh);
  VFSD_CHECK(sm.has_value(), "split_longest_edges: the mesh is not manifold");
  using Edge = SurfaceMesh::Edge_index;
  using Halfedge = SurfaceMesh::Halfedge_index;
  const auto length2 = [&](Edge e) {
    const Halfedge h = sm->halfedge(e);
    return CGAL::squared_distance(sm->point(sm->source(h)), sm->point(sm->target(h)));
  };
  // Longest first; an entry is stale when its edge has been split since (its length changed).
  std::priority_queue<std::pair<double, std::uint32_t>> queue;
  const auto push = [&](Edge e) { queue.emplace(length2(e), static_cast<std::uint32_t>(e.idx())); };
  for (Edge e : sm->edges()) push(e);
  while (static_cast<int>(sm->number_of_vertices()) < target_vertices && !queue.empty()) {
    const auto [l2, idx] = queue.top();
    queue.pop();
    const Edge e(idx);
    if (l2 != length2(e) || l2 <= 0.0) continue;
    const Halfedge h = sm->halfedge(e);  // u → v
    const auto u = sm->point(sm->source(h)), v = sm->point(sm->target(h));
    const Halfedge hnew = CGAL::Euler::split_edge(h, *sm);  // u → m, followed by h: m → v
    sm->point(sm->target(hnew)) = CGAL::midpoint(u, v);
    push(sm->edge(hnew));
    push(sm->edge(h));
    // Triangulate the two faces that became quads: connect m to the opposite corner.
    if (!sm->is_border(hnew)) push(sm->edge(CGAL::Euler::split_face(hnew, sm->next(h), *sm)));
    const Halfedge oh = sm->opposite(h), ohnew = sm->opposite(hnew);  // v → m, m → u
    if (!sm->is_border(oh)) push(sm->edge(CGAL::Euler::split_face(oh, sm->next(ohnew), *sm)));
  }
  return cgal::from_surface_mesh(*sm);
}

}  // namespace vfsd::datasets
