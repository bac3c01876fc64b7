// NormalsPlan (src/mesh/normals_plan.h): the planned vertices are exactly those whose normal can change
// when the `moving` vertices move (group −1, the rest group 0), and their normals equal the full
// computation's bit for bit.
#include "mesh/normals_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh/builtin.h"

namespace vfsd {
namespace {

// A box with `moving` = the vertices with z in (z0, z1), displaced pseudo-randomly.
struct Moved {
  Mesh rest;
  Positions moved;
  std::vector<int> moving;
};

Moved moved_box(int n, double z0 = 2.0, double z1 = 2.5) {
  Moved m;
  m.rest = make_box({1.0, 1.0, 4.0, n, n, 4 * n});
  m.moved = m.rest.V;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  for (int v = 0; v < m.rest.num_vertices(); ++v)
    if (m.rest.V(v, 2) > z0 && m.rest.V(v, 2) < z1) {
      m.moving.push_back(v);
      for (int c = 0; c < 3; ++c) m.moved(v, c) += u(rng);
    }
  return m;
}

// The plan's groups: −1 for the moving vertices, 0 (one motion: rest) for the others.
std::vector<int> groups(int num_vertices, const std::vector<int>& moving) {
  std::vector<int> g(static_cast<std::size_t>(num_vertices), 0);
  for (int v : moving) g[v] = -1;
  return g;
}

TEST(NormalsPlan, PlannedNormalsEqualTheFullComputationAndTheOthersDoNotChange) {
  const Moved m = moved_box(16);
  const NormalsPlan plan(m.rest.F, groups(m.rest.num_vertices(), m.moving));
  ASSERT_FALSE(plan.all());
  EXPECT_GT(plan.vertices().size(), m.moving.size());  // the moving vertices and their one-rings
  EXPECT_LT(plan.vertices().size(), static_cast<std::size_t>(m.rest.num_vertices()));
  const Positions full_rest = vertex_normals(m.rest.V, m.rest.F), full_moved = vertex_normals(m.moved, m.rest.F);
  Positions N = Positions::Constant(m.rest.num_vertices(), 3, 7.0);  // rows outside the plan must stay 7
  plan.compute(m.moved, m.rest.F, N);
  std::vector<unsigned char> planned(m.rest.num_vertices(), 0);
  for (int v : plan.vertices()) planned[v] = 1;
  for (int v : m.moving) EXPECT_TRUE(planned[v]) << v;
  for (int v = 0; v < m.rest.num_vertices(); ++v) {
    if (planned[v]) {
      EXPECT_TRUE((N.row(v).array() == full_moved.row(v).array()).all()) << v;
    } else {
      EXPECT_TRUE((N.row(v).array() == 7.0).all()) << v;
      // Outside the plan the moved mesh's normals are the rest ones, bit for bit.
      EXPECT_TRUE((full_moved.row(v).array() == full_rest.row(v).array()).all()) << v;
    }
  }
}

TEST(NormalsPlan, PartsAreBitIdenticalForAnyThreadCount) {
  const Moved m = moved_box(64, 0.5, 3.5);  // the plan has more than kParallelNormalsVertices vertices
  const NormalsPlan plan(m.rest.F, groups(m.rest.num_vertices(), m.moving));
  ASSERT_GE(static_cast<int>(plan.vertices().size()), kParallelNormalsVertices);
  Positions one = Positions::Zero(m.rest.num_vertices(), 3);
  plan.compute(m.moved, m.rest.F, one, 1);
  for (int threads : {2, 3, 0}) {
    Positions N = Positions::Zero(m.rest.num_vertices(), 3);
    plan.compute(m.moved, m.rest.F, N, threads);
    EXPECT_TRUE((N.array() == one.array()).all()) << threads << " threads";
  }
}

TEST(NormalsPlan, AnEmptyMovingSetPlansAndWritesNothing) {
  const Moved m = moved_box(8);
  EXPECT_TRUE(NormalsPlan(m.rest.num_vertices()).all());
  const NormalsPlan none(m.rest.F, groups(m.rest.num_vertices(), {}));
  EXPECT_FALSE(none.all());
  EXPECT_TRUE(none.vertices().empty());
  Positions Z = Positions::Constant(m.rest.num_vertices(), 3, 3.0);
  none.compute(m.moved, m.rest.F, Z);
  EXPECT_TRUE((Z.array() == 3.0).all());
}

}  // namespace
}  // namespace vfsd
