// Conforming longest-edge bisection (mesh/edge_bisection.h): no T-junctions, the same surface and volume.
#include "mesh/edge_bisection.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "core/errors.h"
#include "mesh/builtin.h"

namespace vfsd {
namespace {

/// Every directed half-edge once and its opposite once: a closed, consistently oriented 2-manifold.
void expect_closed_oriented_manifold(const Mesh& m) {
  std::map<std::pair<int, int>, int> half;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) ++half[{m.F(f, c), m.F(f, (c + 1) % 3)}];
  for (const auto& [e, n] : half) {
    EXPECT_EQ(n, 1) << "half-edge (" << e.first << ", " << e.second << ") " << n << " times";
    EXPECT_EQ(half.count({e.second, e.first}), 1u) << "half-edge (" << e.first << ", " << e.second << ") has no opposite";
  }
  const EdgeFaces ef = edge_faces(m.F);
  for (const auto& [k, faces] : ef) EXPECT_EQ(faces.size(), 2u);
}

TEST(EdgeBisection, ClosureHoldsTheLongestEdgeOfEveryTouchedFace) {
  const Mesh m = make_builtin_mesh("builtin:cylinder?segments=12&rings=6");
  const EdgeFaces ef = edge_faces(m.F);
  const std::vector<std::uint64_t> closed = longest_edge_closure(m.V, m.F, ef, {ef.begin()->first});
  std::set<std::uint64_t> in(closed.begin(), closed.end());
  for (int f = 0; f < m.num_faces(); ++f) {
    bool touched = false;
    for (int c = 0; c < 3; ++c) touched |= in.count(MeshEdge::of(m.F(f, c), m.F(f, (c + 1) % 3)).key()) > 0;
    if (!touched) continue;
    const int c = longest_edge_corner(m.V, m.F, f);
    EXPECT_TRUE(in.count(MeshEdge::of(m.F(f, c), m.F(f, (c + 1) % 3)).key())) << "face " << f;
  }
}

TEST(EdgeBisection, RandomRoundsStayConformingWithTheRestVolume) {
  Mesh m = make_builtin_mesh("builtin:cylinder?segments=12&rings=6");
  const double v0 = signed_volume(m.V, m.F);
  const Positions original = m.V;
  std::mt19937 rng(7);
  for (int round = 0; round < 6; ++round) {
    const EdgeFaces ef = edge_faces(m.F);
    std::vector<std::uint64_t> marked;
    for (const auto& [k, faces] : ef)
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.1) marked.push_back(k);
    const std::vector<std::uint64_t> closed = longest_edge_closure(m.V, m.F, ef, marked);
    const int n = m.num_vertices();
    const Bisection b = bisect_edges(m, closed);
    ASSERT_EQ(b.mesh.num_vertices(), n + static_cast<int>(closed.size()));
    // Faces: each face with j split edges becomes j + 1 faces.
    EXPECT_EQ(b.mesh.num_faces(), m.num_faces() + 2 * static_cast<int>(closed.size()));
    for (std::size_t i = 0; i < closed.size(); ++i) {
      const MeshEdge e = b.parents[i];
      EXPECT_EQ((b.mesh.V.row(n + static_cast<int>(i)) - 0.5 * (m.V.row(e.a) + m.V.row(e.b))).norm(), 0.0);
    }
    EXPECT_TRUE((b.mesh.V.topRows(n).array() == m.V.array()).all());  // original vertices keep index and place
    m = b.mesh;
    expect_closed_oriented_manifold(m);
  }
  EXPECT_TRUE((m.V.topRows(original.rows()).array() == original.array()).all());
  EXPECT_GT(m.num_vertices(), 2 * original.rows());
  EXPECT_LT(std::abs(signed_volume(m.V, m.F) - v0) / v0, 1e-12);
}

TEST(EdgeBisection, LengthsFromOtherPositionsPickTheCutAndStayConforming) {
  // The refinement ranks edges by their deformed length: here an anisotropic stretch (x × 20) of the mesh,
  // so the faces are cut across x although their rest-longest edges run along the cylinder's axis.
  Mesh m = make_builtin_mesh("builtin:cylinder?segments=12&rings=6");
  const double v0 = signed_volume(m.V, m.F);
  const auto stretched = [](const Positions& V) {
    Positions L = V;
    L.col(0) *= 20.0;
    return L;
  };
  std::mt19937 rng(11);
  int cut_differs = 0;
  for (int round = 0; round < 4; ++round) {
    const Positions L = stretched(m.V);
    const EdgeFaces ef = edge_faces(m.F);
    std::vector<std::uint64_t> marked;
    for (const auto& [k, faces] : ef)
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.15) marked.push_back(k);
    const std::vector<std::uint64_t> closed = longest_edge_closure(L, m.F, ef, marked);
    const std::set<std::uint64_t> in(closed.begin(), closed.end());
    for (int f = 0; f < m.num_faces(); ++f) {
      bool touched = false;
      for (int c = 0; c < 3; ++c) touched = touched || in.count(MeshEdge::of(m.F(f, c), m.F(f, (c + 1) % 3)).key());
      if (!touched) continue;
      const int c = longest_edge_corner(L, m.F, f);
      EXPECT_TRUE(in.count(MeshEdge::of(m.F(f, c), m.F(f, (c + 1) % 3)).key())) << "face " << f;
      cut_differs += c != longest_edge_corner(m.V, m.F, f);
    }
    const Positions two = m.V.topRows(2);
    EXPECT_THROW(bisect_edges(m, closed, &two), InvalidInput);  // wrong row count
    const Bisection b = bisect_edges(m, closed, &L);
    EXPECT_EQ(b.mesh.num_faces(), m.num_faces() + 2 * static_cast<int>(closed.size()));
    m = b.mesh;
    expect_closed_oriented_manifold(m);
  }
  EXPECT_GT(cut_differs, 0);  // the stretch did change which edge is cut
  EXPECT_LT(std::abs(signed_volume(m.V, m.F) - v0) / v0, 1e-12);
}

TEST(EdgeBisection, RefusesAnUnclosedSet) {
  const Mesh m = make_builtin_mesh("builtin:box?nx=2&ny=2&nz=2");
  const EdgeFaces ef = edge_faces(m.F);
  // An edge that is the longest edge of none of its faces (a grid square's side; the diagonal is longer).
  for (const auto& [k, faces] : ef) {
    bool longest = false;
    for (int f : faces) {
      const int c = longest_edge_corner(m.V, m.F, f);
      longest |= MeshEdge::of(m.F(f, c), m.F(f, (c + 1) % 3)).key() == k;
    }
    if (longest) continue;
    EXPECT_THROW(bisect_edges(m, {k}), InvalidInput);
    return;
  }
  FAIL() << "no short edge found";
}

}  // namespace
}  // namespace vfsd
