// The VFSD front shared by the CPU and GLSL deformers: what happens around the backend's path-line step.
#include "deform/vfsd_front.h"

#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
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
