#pragma once
/// \file mesh.h
/// The triangle mesh of the testbed: plain Eigen matrices, libigl style, plus derived connectivity.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <vector>

namespace vfsd {

using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3>;  ///< #V×3 vertex positions
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3>;         ///< #F×3 vertex indices, counter-clockwise

/// A triangle mesh. Faces are oriented counter-clockwise seen from outside (outward normals).
struct Mesh {
  Positions V;  ///< #V×3 positions
  Faces F;      ///< #F×3 zero-based vertex indices

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
};

/// Vertex adjacency (one-ring neighbours over mesh edges), each list sorted and free of duplicates.
/// \pre every index in F is in [0, #V).
std::vector<std::vector<int>> vertex_adjacency(const Faces& F, int num_vertices);

/// Length of the diagonal of the axis-aligned bounding box of V (0 for fewer than two points).
double bounding_box_diagonal(const Positions& V);

/// Signed enclosed volume Σ x₀·(x₁×x₂)/6 over faces: positive for a closed, outward-oriented mesh.
/// Meaningful only for closed meshes (metrics/ checks closedness; this is the raw sum).
double signed_volume(const Positions& V, const Faces& F);

/// Area-weighted vertex normals (unit length; zero for isolated vertices). From kParallelNormalsVertices
/// (normals_plan.h) on, in `threads` parts (0: the current TBB arena's concurrency), bit-identical for any
/// thread count.
Positions vertex_normals(const Positions& V, const Faces& F, int threads = 0);

/// Mean edge length over all face edges (each interior edge counted twice).
double mean_edge_length(const Positions& V, const Faces& F);

/// True if every coordinate of V is finite.
bool all_finite(const Positions& V);

}  // namespace vfsd
