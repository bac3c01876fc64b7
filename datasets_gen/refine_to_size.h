#pragma once
/// \file refine_to_size.h
/// Refining a mesh to a given vertex count without changing its shape (Table 1 at the paper's mesh
/// sizes, issue 20): longest-edge bisection (mesh_checks.h split_longest_edges), one new vertex per
/// split at the midpoint of the currently longest edge, so the count is met exactly and the surface
/// stays the same point set. Loop subdivision would smooth the shape and only reach 4ⁿ× the count.

#include "mesh/mesh.h"

namespace vfsd::datasets {

struct RefinedToSize {
  Mesh mesh;
  int added_vertices = 0;         ///< vertices inserted (0: the mesh already had the count)
  double longest_edge_before = 0.0;
  double longest_edge_after = 0.0;
};

/// The mesh itself when it has `target_vertices` or more; else the mesh bisected to exactly that many
/// vertices. Old vertices keep their indices. \throw InvalidInput for target_vertices < 1 or a
/// non-manifold mesh.
RefinedToSize refine_to_size(const Mesh& mesh, int target_vertices);

}  // namespace vfsd::datasets
