#pragma once
/// \file normals_plan.h
/// Area-weighted vertex normals of a chosen set of vertices (docs/method.md §4i). A deformation that moves
/// parts of a mesh rigidly changes only the normals of the vertices with a face that changes shape; the
/// other normals are the rest normals, rotated with their part. The plan lists those vertices and the faces
/// around them once per mesh, so a frame recomputes them alone.

#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

/// Plans with at least this many vertices are computed in parallel parts (smaller ones: one part).
inline constexpr int kParallelNormalsVertices = 1 << 15;

class NormalsPlan {
 public:
  /// Every vertex of a mesh with `num_vertices` vertices (the plain vertex normals).
  explicit NormalsPlan(int num_vertices);
  /// The corners of every face that can change shape. A face keeps its shape when its three corners move
  /// by one rigid motion: group[v] ≥ 0 names the rigid motion vertex v moves by (equal numbers, the same
  /// motion), −1 a vertex that moves otherwise. So a face is planned when a corner is −1 or its corners'
  /// groups differ; the normals of all other vertices are their rest normals under their group's motion.
  /// \pre every index in F is in [0, group.size()).
  NormalsPlan(const Faces& F, const std::vector<int>& group);

  /// The vertices computed, ascending (empty: every vertex).
  const std::vector<int>& vertices() const { return vertices_; }
  /// True when the plan covers every vertex.
  bool all() const { return all_; }

  /// Writes the unit area-weighted normals of the plan's vertices into those rows of N (zero for a
  /// vertex without faces); other rows are left as they are. Each vertex sums its faces in face order
  /// whatever the thread count (parts own contiguous runs of the plan's vertices), so the result is
  /// bit-identical to one thread's and, for a planned vertex, to the plan of every vertex.
  /// \param threads parts (0: the current TBB arena's concurrency; at most 16); one part below
  ///        kParallelNormalsVertices planned vertices.
  void compute(const Positions& V, const Faces& F, Positions& N, int threads = 0) const;

 private:
  bool all_ = true;
  int num_vertices_ = 0;
  std::vector<int> vertices_;  ///< planned vertices, ascending (empty when all_)
  std::vector<int> slot_;      ///< index in vertices_ of each vertex, −1 if not planned (empty when all_)
  std::vector<int> faces_;     ///< faces with a planned corner, ascending (empty when all_)
};

}  // namespace vfsd
