#pragma once
/// \file cgal_convert.h
/// Private to datasets_gen's two CGAL translation units (mesh_checks.cpp, slicing.cpp): Mesh <->
/// CGAL::Surface_mesh. Never include from a public header.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <optional>

#include "mesh/mesh.h"

namespace vfsd::datasets::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

/// Builds a halfedge mesh; std::nullopt when a face cannot be added (non-manifold input).
inline std::optional<SurfaceMesh> to_surface_mesh(const Mesh& m) {
  SurfaceMesh sm;
  sm.reserve(m.num_vertices(), 3 * m.num_faces() / 2, m.num_faces());
  std::vector<SurfaceMesh::Vertex_index> vi(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) vi[v] = sm.add_vertex(Point(m.V(v, 0), m.V(v, 1), m.V(v, 2)));
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto face = sm.add_face(vi[m.F(f, 0)], vi[m.F(f, 1)], vi[m.F(f, 2)]);
    if (face == SurfaceMesh::null_face()) return std::nullopt;
  }
  return sm;
}

/// Back to plain matrices (vertex indices compacted in index order; faces must be triangles).
inline Mesh from_surface_mesh(const SurfaceMesh& sm) {
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  std::vector<int> id(sm.num_vertices(), -1);
  int n = 0;
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    m.V.row(n) << p.x(), p.y(), p.z();
    id[v.idx()] = n++;
  }
  m.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  int f = 0;
  for (auto face : sm.faces()) {
    int c = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(face), sm)) {
      if (c < 3) m.F(f, c) = id[v.idx()];
      ++c;
    }
    VFSD_ASSERT(c == 3);
    ++f;
  }
  return m;
}

}  // namespace vfsd::datasets::cgal
