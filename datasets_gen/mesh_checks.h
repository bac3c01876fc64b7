#pragma once
/// \file mesh_checks.h
/// CGAL Polygon Mesh Processing behind a plain interface: the real-mesh report (closed, manifold,
/// outward orientation, self-intersections at rest), orientation repair, Loop subdivision and local
/// refinement by splitting long edges. CGAL stays in mesh_checks.cpp.

#include <optional>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd::datasets {

struct MeshCheck {
  int vertices = 0;
  int faces = 0;
  int components = 0;
  int boundary_edges = 0;
  bool closed = false;
  bool manifold = false;
  /// CGAL::Polygon_mesh_processing::is_outward_oriented for closed meshes; for open meshes the sign of
  /// Σ_f area_f n_f·(c_f − centroid) (outward when positive). Empty when the mesh is not manifold.
  std::optional<bool> outward;
  std::string outward_method;      ///< "PMP::is_outward_oriented", "flux heuristic (open mesh)" or ""
  bool self_intersecting = false;  ///< PMP::does_self_intersect
  long self_intersection_pairs = 0;///< number of intersecting face pairs (PMP::self_intersections)
};

/// Runs all checks (self-intersections only when the mesh is manifold, else -1 pairs).
MeshCheck check_mesh(const Mesh& mesh);

/// Reverses every face when `check.outward` is false; returns true if it flipped.
bool fix_orientation(Mesh& mesh, const MeshCheck& check);

/// CGAL::Subdivision_method_3::Loop_subdivision, `iterations` times (vertices grow about 4× each).
/// \throw InvalidInput for a non-manifold mesh.
Mesh loop_subdivide(const Mesh& mesh, int iterations);

/// CGAL::Polygon_mesh_processing::split_long_edges on the edges with at least one endpoint flagged in
/// `near`, until none of them is longer than `max_length`. New vertices lie on the old edges, so the
/// surface geometry is unchanged; vertex order of the old vertices is kept (new ones appended).
/// \throw InvalidInput for a non-manifold mesh.
Mesh split_long_edges_near(const Mesh& mesh, const std::vector<char>& near, double max_length);

/// Longest-edge bisection: splits the currently longest edge at its midpoint (and the one or two
/// faces beside it into two each) until the mesh has `target_vertices` vertices, exactly (or no edge
/// of positive length is left). New vertices lie on the old edges, so the surface geometry is
/// unchanged; old vertices keep their order (new ones appended).
/// \throw InvalidInput for target_vertices < 1 or a non-manifold mesh.
Mesh split_longest_edges(const Mesh& mesh, int target_vertices);

}  // namespace vfsd::datasets
