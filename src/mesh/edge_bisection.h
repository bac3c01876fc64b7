#pragma once
/// \file edge_bisection.h
/// Conforming longest-edge bisection (Rivara) of a triangle mesh: the marked edges, closed so that every
/// face with a marked edge also has its longest edge marked, are split at their midpoints; each face is
/// cut along its longest edge first and its sub-triangles along its other marked edges. Every split edge
/// is split in all its faces, so the result has no T-junction: a closed 2-manifold stays a closed
/// 2-manifold with the same orientation, and the new faces tile the old ones (the surface, hence the
/// enclosed volume, is unchanged up to rounding). Used by the flow-adaptive refinement
/// (deform/refinement.h, docs/method.md "Flow-adaptive refinement").

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

/// An undirected edge {a, b}, stored with a < b.
struct MeshEdge {
  int a = -1, b = -1;
  static MeshEdge of(int u, int v) { return u < v ? MeshEdge{u, v} : MeshEdge{v, u}; }
  std::uint64_t key() const { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }
  static MeshEdge from_key(std::uint64_t k) { return {static_cast<int>(k >> 32), static_cast<int>(k & 0xffffffffu)}; }
  bool operator==(const MeshEdge&) const = default;
};

/// The faces of every edge (one for a boundary edge, two on a manifold, more on a non-manifold mesh).
using EdgeFaces = std::unordered_map<std::uint64_t, std::vector<int>>;
EdgeFaces edge_faces(const Faces& F);

/// The closure of `marked` (edge keys) under the longest-edge rule: repeatedly, a face with a marked edge
/// marks its longest edge (length under the positions V, ties broken by the smaller key; the refinement
/// passes the deformed positions, so faces are cut across their deformed length). Returns the closed set,
/// sorted.
std::vector<std::uint64_t> longest_edge_closure(const Positions& V, const Faces& F, const EdgeFaces& edges,
                                                std::vector<std::uint64_t> marked);

/// The result of one bisection pass.
struct Bisection {
  Mesh mesh;                       ///< original vertices first (same indices), new midpoints appended
  std::vector<MeshEdge> parents;   ///< parents[i]: the edge whose midpoint is vertex #V_old + i
  std::vector<int> face_parents;   ///< face_parents[j]: the input face that output face j lies in
};

/// Splits the edges `closed` (a longest_edge_closure() result; sorted keys) at their midpoints, new vertex
/// #V + i for closed[i], positions 0.5·(a + b). `lengths` are the positions whose edge lengths rank a face's
/// edges (the ones the closure used; nullptr: mesh.V). Any positions give a conforming result: the rule
/// only has to pick one edge per face consistently. \pre closed is closed under the longest-edge rule.
Bisection bisect_edges(const Mesh& mesh, const std::vector<std::uint64_t>& closed, const Positions* lengths = nullptr);

/// The longest edge of face f under the rule of longest_edge_closure (as the corner index c: the edge
/// from F(f, c) to F(f, (c + 1) % 3)).
int longest_edge_corner(const Positions& V, const Faces& F, int f);

}  // namespace vfsd
