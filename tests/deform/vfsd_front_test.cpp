// The VFSD front shared by the CPU and GLSL deformers: what happens around the backend's path-line step.
#include "deform/vfsd_front.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/errors.h"
#include "mesh/mesh.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

TEST(VfsdFront, ReducesStatisticsInVertexOrder) {
  const std::vector<PathStats> stats = {{3, 1, 25}, {7, 0, 43}, {2, 2, 25}};
  const std::vector<unsigned char> violation = {0, 1, 0};
  const IntegrationStats s = reduce_path_stats(stats, violation);
  EXPECT_EQ(s.steps_mean, 4.0);
  EXPECT_EQ(s.steps_max, 7);
  EXPECT_EQ(s.rejected, 3);
  EXPECT_EQ(s.evaluations, 93);
  EXPECT_EQ(s.band_violations, 1);
  EXPECT_EQ(reduce_path_stats({}, {}).steps_mean, 0.0);
}

// The backend sees the support and the scaled motion once; the front moves H ∪ I, keeps O ∪ Fx and reduces.
TEST(VfsdFront, CallsTheBackendStepOnceWithTheScaledMotion) {
  const auto P = test::cylinder_problem();
  VfsdFront front("test", true, true);
  front.prepare(P);
  int calls = 0;
  const DeformResult r = front.deform(0.5, [&](const SupportPathLines& lines) {
    ++calls;
    EXPECT_EQ(lines.motion.angle, P->motion.scaled(0.5).angle);
    EXPECT_EQ(lines.support, P->regions.vertices(Region::Support));
    for (size_t i = 0; i < lines.support.size(); ++i) lines.stats[i] = {2, 1, 19};
  });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(r.integration->steps_mean, 2.0);
  EXPECT_EQ(r.integration->rejected, static_cast<long long>(front.support().size()));
  EXPECT_EQ(r.normals.rows(), P->rest.num_vertices());
  const RigidMotion m = P->motion.scaled(0.5);
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    if (P->regions.is_rigid(v)) {
      EXPECT_EQ(r.positions.row(v), m.apply(P->rest.V.row(v).transpose()).transpose());
    } else if (P->regions.labels[v] != Region::Support) {
      EXPECT_EQ(r.positions.row(v), P->rest.V.row(v));
    }
  }
  EXPECT_TRUE(front.last_preflight().ok);
}

TEST(VfsdFront, NormalsFollowFacesBetweenTheInnerAndTheOuterBand) {
  // The regions allow I–O edges: with the support relabelled as inner band (z > 2) and outer band (z ≤ 2),
  // faces join a rigidly moving corner to a fixed one and no support is left. Their corners' normals must
  // still be the deformed mesh's (docs/method.md §4i): to rounding on H ∪ I, bit for bit elsewhere.
  const auto P = test::cylinder_problem();
  auto Q = std::make_shared<Problem>(*P);
  for (int v = 0; v < Q->rest.num_vertices(); ++v)
    if (Q->regions.labels[v] == Region::Support) {
      const Region r = Q->rest.V(v, 2) > 2.0 ? Region::InnerBand : Region::OuterBand;
      --Q->regions.counts[static_cast<int>(Region::Support)];
      ++Q->regions.counts[static_cast<int>(r)];
      Q->regions.labels[v] = r;
    }
  VfsdFront front("test", false, true);
  front.prepare(Q);
  ASSERT_TRUE(front.support().empty());
  const DeformResult r = front.deform(1.0, [](const SupportPathLines&) {});
  const Positions N = vertex_normals(r.positions, Q->rest.F);
  int mixed = 0;  // vertices of the I–O faces
  for (Eigen::Index f = 0; f < Q->rest.F.rows(); ++f) {
    bool rigid = false, fixed = false;
    for (int c = 0; c < 3; ++c) {
      rigid = rigid || Q->regions.is_rigid(Q->rest.F(f, c));
      fixed = fixed || Q->regions.labels[Q->rest.F(f, c)] == Region::OuterBand;
    }
    mixed += rigid && fixed;
  }
  ASSERT_GT(mixed, 0);
  for (int v = 0; v < Q->rest.num_vertices(); ++v) {
    EXPECT_LT((r.normals.row(v) - N.row(v)).norm(), 1e-12) << v;
    if (!Q->regions.is_rigid(v)) EXPECT_TRUE((r.normals.row(v).array() == N.row(v).array()).all()) << v;
  }
}

TEST(VfsdFront, IdentityNeedsNoBackend) {
  const auto P = test::cylinder_problem();
  VfsdFront front("test", true, false);
  front.prepare(P);
  const DeformResult r = front.deform(0.0, [](const SupportPathLines&) { FAIL() << "integrated the identity"; });
  EXPECT_TRUE((r.positions.array() == P->rest.V.array()).all());
  EXPECT_EQ(r.integration->evaluations, 0);
  EXPECT_EQ(r.normals.rows(), 0);
}

TEST(VfsdFront, PathLineFailuresAndTouchingTubesAreTyped) {
  const auto P = test::cylinder_problem();
  VfsdFront front("test", true, true);
  front.prepare(P);
  const std::string failure = path_line_failure(PathLineFailure::TooManySteps, {0.25, 7}, P->integration);
  try {
    front.deform(1.0, [&](const SupportPathLines&) { throw IntegrationFailure(failure); });
    FAIL() << "no exception";
  } catch (const SolverFailure& e) {
    EXPECT_EQ(std::string(e.what()), "vfsd: " + failure);
  }
  VfsdFront touching("test", true, true);
  touching.prepare(test::cylinder_problem({.z_inner = 3.0, .z_outer = 1.0}));
  try {
    touching.deform(1.0, [](const SupportPathLines&) { FAIL() << "integrated past the pre-flight"; });
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("pre-flight (amount 1): the inner and outer tubes touch", 0), 0u) << e.what();
  }
  EXPECT_FALSE(touching.last_preflight().ok);
}

}  // namespace
}  // namespace vfsd
