#include "mesh/mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/builtin.h"
#include "mesh/normals_plan.h"

namespace vfsd {
namespace {

// Unit tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1), outward faces; volume 1/6.
Mesh tetrahedron() {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

TEST(MeshTest, SignedVolumeOfTetrahedron) {
  const Mesh m = tetrahedron();
  EXPECT_NEAR(signed_volume(m.V, m.F), 1.0 / 6.0, 1e-15);
  // Reversing every face flips the sign.
  Faces flipped = m.F;
  flipped.col(1).swap(flipped.col(2));
  EXPECT_NEAR(signed_volume(m.V, flipped), -1.0 / 6.0, 1e-15);
}

TEST(MeshTest, AdjacencyIsSortedUniqueAndSymmetric) {
  const Mesh m = make_cylinder({1.0, 2.0, 12, 6, -1});
  const auto adj = vertex_adjacency(m.F, m.num_vertices());
  ASSERT_EQ(static_cast<int>(adj.size()), m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) {
    EXPECT_TRUE(std::is_sorted(adj[v].begin(), adj[v].end()));
    EXPECT_EQ(std::adjacent_find(adj[v].begin(), adj[v].end()), adj[v].end());
    for (int w : adj[v]) {
      EXPECT_NE(w, v);
      EXPECT_TRUE(std::binary_search(adj[w].begin(), adj[w].end(), v)) << v << " -> " << w;
    }
  }
  // Tetrahedron: every vertex sees the other three.
  const Mesh t = tetrahedron();
  for (const auto& list : vertex_adjacency(t.F, 4)) EXPECT_EQ(list.size(), 3u);
}

TEST(MeshTest, AdjacencyLeavesIsolatedVerticesEmpty) {
  Mesh t = tetrahedron();
  const auto adj = vertex_adjacency(t.F, 6);
  EXPECT_TRUE(adj[4].empty());
  EXPECT_TRUE(adj[5].empty());
}

TEST(MeshTest, BoundingBoxDiagonal) {
  Positions V(3, 3);
  V << 0, 0, 0, 1, 2, 2, 0.5, 0.5, 0.5;
  EXPECT_DOUBLE_EQ(bounding_box_diagonal(V), 3.0);
  EXPECT_EQ(bounding_box_diagonal(V.topRows(1)), 0.0);
  EXPECT_EQ(bounding_box_diagonal(Positions(0, 3)), 0.0);
}

TEST(MeshTest, VertexNormalsAreUnitAndOutwardOnBox) {
  const Mesh box = make_box({2.0, 1.0, 3.0, 4, 2, 6});
  const Positions N = vertex_normals(box.V, box.F);
  const Eigen::RowVector3d centre(1.0, 0.5, 1.5);
  for (int v = 0; v < box.num_vertices(); ++v) {
    EXPECT_NEAR(N.row(v).norm(), 1.0, 1e-12) << "vertex " << v;
    EXPECT_GT(N.row(v).dot(box.V.row(v) - centre), 0.0) << "vertex " << v << " normal points inward";
  }
  // A vertex in the middle of the +z face has normal exactly +z.
  for (int v = 0; v < box.num_vertices(); ++v) {
    const auto p = box.V.row(v);
    if (p.z() == 3.0 && p.x() == 1.0 && p.y() == 0.5) {
      EXPECT_NEAR(N(v, 2), 1.0, 1e-12);
    }
  }
}

TEST(MeshTest, VertexNormalsZeroForIsolatedVertex) {
  Mesh t = tetrahedron();
  t.V.conservativeResize(5, 3);
  t.V.row(4) << 5, 5, 5;
  const Positions N = vertex_normals(t.V, t.F);
  EXPECT_EQ(N.row(4).norm(), 0.0);
}

TEST(MeshTest, VertexNormalsInPartsAreBitIdenticalForAnyThreadCount) {
  // Above kParallelNormalsVertices the normals are formed in one part per thread; each vertex's sum keeps the
  // face order, so every thread count gives the same bits, and the sum equals a plain face loop to rounding.
  Mesh box = make_box({1.0, 2.0, 3.0, 60, 80, 100});
  ASSERT_GE(box.V.rows(), kParallelNormalsVertices);
  for (Eigen::Index v = 0; v < box.V.rows(); ++v)  // bend it, so the normals vary
    box.V(v, 0) += 0.1 * std::sin(3.0 * box.V(v, 2)) + 0.05 * box.V(v, 1) * box.V(v, 1);
  const Positions one = vertex_normals(box.V, box.F, 1);
  for (int threads : {2, 3, 7, 0}) {
    const Positions N = vertex_normals(box.V, box.F, threads);
    EXPECT_TRUE((N.array() == one.array()).all()) << threads << " threads";
  }
  Positions sum = Positions::Zero(box.V.rows(), 3);
  for (Eigen::Index f = 0; f < box.F.rows(); ++f) {
    const Eigen::Vector3d a = box.V.row(box.F(f, 0)), b = box.V.row(box.F(f, 1)), c = box.V.row(box.F(f, 2));
    for (int k = 0; k < 3; ++k) sum.row(box.F(f, k)) += (b - a).cross(c - a).transpose();
  }
  double worst = 0.0;
  for (Eigen::Index v = 0; v < box.V.rows(); ++v) worst = std::max(worst, (one.row(v) - sum.row(v).normalized()).norm());
  EXPECT_LT(worst, 1e-14);
}

TEST(MeshTest, MeanEdgeLength) {
  // Unit right triangle: edges 1, 1, sqrt 2.
  Positions V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Faces F(1, 3);
  F << 0, 1, 2;
  EXPECT_NEAR(mean_edge_length(V, F), (2.0 + std::sqrt(2.0)) / 3.0, 1e-15);
  EXPECT_EQ(mean_edge_length(V, Faces(0, 3)), 0.0);
}

TEST(MeshTest, AllFinite) {
  Positions V = Positions::Zero(2, 3);
  EXPECT_TRUE(all_finite(V));
  V(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(all_finite(V));
  V(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(all_finite(V));
}

}  // namespace
}  // namespace vfsd
