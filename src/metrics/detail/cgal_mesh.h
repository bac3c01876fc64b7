#pragma once
/// \file detail/cgal_mesh.h
/// Internal: Eigen mesh → CGAL::Surface_mesh (EPICK). Included only by the CGAL translation units of
/// the metrics module (volume.cpp, self_intersections.cpp).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <optional>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd::detail {

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = CgalKernel::Point_3;
using CgalMesh = CGAL::Surface_mesh<CgalPoint>;

/// Builds a Surface_mesh whose vertex i and face f are the rows i of V and f of F (insertion order).
/// Returns nullopt and sets `why` when Surface_mesh refuses a face (non-manifold or inconsistently
/// oriented connectivity), naming the face index.
inline std::optional<CgalMesh> to_cgal_mesh(const Positions& V, const Faces& F, std::string& why) {
  CgalMesh m;
  m.reserve(static_cast<CgalMesh::size_type>(V.rows()), static_cast<CgalMesh::size_type>(3 * F.rows()),
            static_cast<CgalMesh::size_type>(F.rows()));
  std::vector<CgalMesh::Vertex_index> vi(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) vi[i] = m.add_vertex(CgalPoint(V(i, 0), V(i, 1), V(i, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto fi = m.add_face(vi[F(f, 0)], vi[F(f, 1)], vi[F(f, 2)]);
    if (fi == CgalMesh::null_face()) {
      why = "face " + std::to_string(f) + " (" + std::to_string(F(f, 0)) + ", " + std::to_string(F(f, 1)) + ", " +
            std::to_string(F(f, 2)) + ") makes the connectivity non-manifold or inconsistently oriented";
      return std::nullopt;
    }
  }
  return m;
}

}  // namespace vfsd::detail
