// docs/method.md §8 items 17, 18, 20–23, 25 and the issue's done-when figures for the CPU VFSD deformer.
#include "deform/vfsd_deformer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "field/deformation_field.h"
#include "mesh/mesh.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

double volume_change(const Problem& P, const Positions& X) {
  const double v0 = signed_volume(P.rest.V, P.rest.F);
  return (signed_volume(X, P.rest.F) - v0) / v0;
}

DeformResult run(const std::shared_ptr<Problem>& P, double amount = 1.0, int threads = 0) {
  VfsdDeformer d({.threads = threads});
  d.prepare(P);
  return d.deform(amount);
}

const char* kRotate60 = R"({"type":"rotate","axis":[1,0,0],"angle_deg":60})";
const char* kTranslate = R"({"type":"translate","offset":[0,0.8,0.4]})";

TEST(VfsdDeformer, PiecewiseSemantics) {
  // docs/method.md §8.22: O ∪ Fx bit-identical to rest; H ∪ I equal T_1 in closed form to 1e-12.
  const auto P = test::cylinder_problem();
  const DeformResult r = run(P);
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    const Region reg = P->regions.labels[v];
    if (reg == Region::OuterBand || reg == Region::Fixed) {
      for (int c = 0; c < 3; ++c) EXPECT_EQ(r.positions(v, c), P->rest.V(v, c));
    } else if (P->regions.is_rigid(v)) {
      EXPECT_LT((r.positions.row(v).transpose() - P->motion.apply(P->rest.V.row(v).transpose())).norm(), 1e-12);
    }
  }
  ASSERT_TRUE(r.integration.has_value());
  EXPECT_EQ(r.integration->band_violations, 0);  // docs/method.md §8.18
  EXPECT_GT(r.integration->steps_mean, 1.0);
  EXPECT_EQ(r.normals.rows(), P->rest.num_vertices());
  // The normals are recomputed around the support only and rotated on H ∪ I (docs/method.md §4i): they are
  // the deformed mesh's normals to rounding (a rotated rest normal against one recomputed from rounded
  // positions: about ε·|x − c| / edge length, 1e-14 here; 1e-12 leaves room), bit for bit off H ∪ I.
  const Positions N = vertex_normals(r.positions, P->rest.F);
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    EXPECT_LT((r.normals.row(v) - N.row(v)).norm(), 1e-12) << v;
    if (!P->regions.is_rigid(v)) EXPECT_TRUE((r.normals.row(v).array() == N.row(v).array()).all()) << v;
  }
}

TEST(VfsdDeformer, ZeroMotionIsBitExactIdentity) {
  // docs/method.md §8.21, for amount 0 and for a zero angle.
  const auto P = test::cylinder_problem();
  const DeformResult a = run(P, 0.0);
  EXPECT_TRUE((a.positions.array() == P->rest.V.array()).all());
  const auto Z = test::cylinder_problem({.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":0})"});
  EXPECT_TRUE((run(Z).positions.array() == Z->rest.V.array()).all());
  const auto T = test::cylinder_problem({.motion = R"({"type":"translate","offset":[0,0,0]})"});
  EXPECT_TRUE((run(T).positions.array() == T->rest.V.array()).all());
}

TEST(VfsdDeformer, DeterministicAcrossThreadCounts) {
  // docs/method.md §8.25: vertices are independent, so 1 and 2 threads give bit-identical output.
  const auto P = test::cylinder_problem();
  const DeformResult one = run(P, 1.0, 1), two = run(P, 1.0, 2);
  EXPECT_TRUE((one.positions.array() == two.positions.array()).all());
  EXPECT_EQ(one.integration->evaluations, two.integration->evaluations);
}

TEST(VfsdDeformer, ScenarioStepLimitsReachTheIntegrator) {
  // "integration.h_initial" / "h_max" (docs/design.md): the problem's DOPRI5 gets them, and larger steps
  // on this smooth support take fewer evaluations for positions within the tolerance's reach of the default.
  const auto P = test::cylinder_problem();
  const auto Q = test::cylinder_problem({.integration = R"({"method":"dopri5","tolerance":1e-7,"h_initial":0.5,"h_max":1.0})"});
  EXPECT_EQ(Q->integration.h_initial, 0.5);
  EXPECT_EQ(Q->integration.h_max, 1.0);
  EXPECT_EQ(P->integration.h_max, IntegratorSettings{}.h_max);
  const DeformResult a = run(P), b = run(Q);
  EXPECT_LT(b.integration->evaluations, a.integration->evaluations);
  EXPECT_LT((a.positions - b.positions).rowwise().norm().maxCoeff(), 1e-4 * P->bbox_diagonal);
}

TEST(VfsdDeformer, TolerancesBelowTheFloatReachRunTheDoubleKernel) {
  // kSingleMinTolerance: the float velocity's rounding entered DOPRI5's estimate, 843 accepted steps per path
  // line at tolerance 1e-12 on this bend (65 in double, 30 at 1e-10 in float).
  for (const auto& [text, tol] : {std::pair<std::string, double>{"1e-10", 1e-10}, {"1e-12", 1e-12}}) {
    const auto P = test::cylinder_problem({.integration = R"({"method":"dopri5","tolerance":)" + text + "}"});
    VfsdDeformer d;
    d.prepare(P);
    const DeformResult r = d.deform(1.0);
    const std::string code = d.backend_info().at(0).second;
    EXPECT_EQ(code.find("-single") != std::string::npos, tol >= kSingleMinTolerance && code != "portable") << code;
    EXPECT_LT(r.integration->steps_mean, 100.0) << "tolerance " << tol << ", kernel " << code;
  }
}

TEST(VfsdDeformer, VolumeOnClosedCylinderIsSecondOrderInEdgeLength) {
  // docs/method.md §8.23. Measured (this implementation, DOPRI5 1e-7): 60° bend +5.5e-4 (32×40) and
  // +1.3e-4 (64×80); translation +6.1e-4 and +1.5e-4: ratios ≈ 4, the O(h²) of docs/method.md §0.5.
  for (const char* motion : {kRotate60, kTranslate}) {
    const auto coarse = test::cylinder_problem({.segments = 32, .rings = 40, .motion = motion});
    const auto fine = test::cylinder_problem({.segments = 64, .rings = 80, .motion = motion});
    const double dv_coarse = volume_change(*coarse, run(coarse).positions);
    const double dv_fine = volume_change(*fine, run(fine).positions);
    EXPECT_LT(std::abs(dv_coarse), 1e-3) << motion;
    const double ratio = std::abs(dv_coarse) / std::abs(dv_fine);
    EXPECT_GT(ratio, 3.0) << motion;
    EXPECT_LT(ratio, 5.0) << motion;
  }
}

TEST(VfsdDeformer, VolumeDoesNotDependOnTheIntegratorOnceConverged) {
  // docs/method.md §8.23: tightening the tolerance beyond convergence changes ΔV/V by < 10 %.
  const auto a = test::cylinder_problem({.motion = kRotate60, .integration = R"({"method":"dopri5","tolerance":1e-7})"});
  const auto b = test::cylinder_problem({.motion = kRotate60, .integration = R"({"method":"dopri5","tolerance":1e-9})"});
  const auto c = test::cylinder_problem({.motion = kRotate60, .integration = R"({"method":"rk4","steps":200})"});
  const double va = volume_change(*a, run(a).positions), vb = volume_change(*b, run(b).positions);
  const double vc = volume_change(*c, run(c).positions);
  EXPECT_LT(std::abs(va - vb), 0.1 * std::abs(vb));
  EXPECT_LT(std::abs(vc - vb), 0.1 * std::abs(vb));
}

TEST(VfsdDeformer, NinetyDegreeCylinderBendAtDefaultResolution) {
  // Issue 2 done-when: the 90° bend of the default 64×80 cylinder gives |ΔV/V| < 2e-4.
  const auto P = test::cylinder_problem({.segments = 64, .rings = 80});
  const DeformResult r = run(P);
  EXPECT_LT(std::abs(volume_change(*P, r.positions)), 2e-4);
  EXPECT_EQ(r.integration->band_violations, 0);
}

TEST(VfsdDeformer, TimeReparametrisation) {
  // docs/method.md §8.20: deform(λ) equals the state at t = λ of the full deformation.
  const auto P = test::cylinder_problem();
  const DeformationField full(P->boundaries.inner, P->boundaries.outer, P->boundaries.params, P->motion,
                              MotionField::from_motion(P->motion));
  const auto v = [&](const Eigen::Vector3d& x, double t) { return full.velocity(x, t); };
  for (double lambda : {0.3, 0.7}) {
    const DeformResult r = run(P, lambda);
    double worst = 0;
    for (int s : P->regions.vertices(Region::Support)) {
      const Eigen::Vector3d x = integrate_dopri5(v, P->rest.V.row(s).transpose(), 0, lambda, P->integration);
      worst = std::max(worst, (x - r.positions.row(s).transpose()).norm());
    }
    EXPECT_LT(worst, 200 * P->integration.atol) << "lambda " << lambda;  // two independent 100·atol paths
  }
}

TEST(VfsdDeformer, PointsInsideTheInnerTubeMoveRigidly) {
  // docs/method.md §8.17: where b ≡ 1 the path line lands on T_1(x), for rotation and translation.
  for (const char* motion : {kRotate60, kTranslate}) {
    const auto P = test::cylinder_problem({.motion = motion});
    const DeformationField f(P->boundaries.inner, P->boundaries.outer, P->boundaries.params, P->motion,
                             MotionField::from_motion(P->motion));
    const auto v = [&](const Eigen::Vector3d& x, double t) { return f.velocity(x, t); };
    for (const auto& p : P->boundaries.inner.points()) {
      const Eigen::Vector3d x0 = p + Eigen::Vector3d(0.01, -0.02, 0.03);  // inside the tube (d < t)
      ASSERT_LT(P->boundaries.inner.value(x0), P->boundaries.params.t_inner);
      const Eigen::Vector3d x1 = integrate_dopri5(v, x0, 0, 1, P->integration);
      EXPECT_LT((x1 - P->motion.apply(x0)).norm(), 10 * P->integration.atol) << motion;
    }
  }
}

TEST(VfsdDeformer, InnerTubeSurfaceIsMaterial) {
  // docs/method.md §8.18: points started on the inner tube surface stay on the moving tube.
  const auto P = test::cylinder_problem();
  const auto& in = P->boundaries.inner;
  const double ti = P->boundaries.params.t_inner;
  const DeformationField f(in, P->boundaries.outer, P->boundaries.params, P->motion, MotionField::from_motion(P->motion));
  const auto v = [&](const Eigen::Vector3d& x, double t) { return f.velocity(x, t); };
  IntegratorSettings s = P->integration;
  int tested = 0;
  for (int j = 0; j < 8; ++j) {
    // March from a mid-edge point towards −z (towards the support) and bisect for d = t_i.
    const Eigen::Vector3d m = 0.5 * (in.points()[j] + in.points()[(j + 1) % 8]);
    const Eigen::Vector3d dir = Eigen::Vector3d(0.3 * m.x(), 0.3 * m.y(), -1.0).normalized();
    double lo = 0, hi = 0.5;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (in.value(m + mid * dir) <= ti ? lo : hi) = mid;
    }
    const Eigen::Vector3d x0 = m + lo * dir;
    const Eigen::Vector3d x1 = integrate_dopri5(v, x0, 0, 1, s);
    EXPECT_LT(std::abs(in.value(P->motion.apply_inverse(x1)) - ti), 10 * s.atol) << "edge " << j;
    ++tested;
  }
  EXPECT_EQ(tested, 8);
}

TEST(VfsdDeformer, TwistKeepsVolumeAndBands) {
  // A 60° twist about the cylinder's own axis shears the side facets: measured ΔV/V −1.5e-3 (32×40),
  // −3.7e-4 (64×80), −9.2e-5 (128×160) with the rotation field; −1.3e-3 / −3.2e-4 with the quadratic
  // one. Second order in the edge length, like the bends.
  for (const char* motion : {R"({"type":"twist","angle_deg":60})", R"({"type":"twist","angle_deg":60,"field":"quadratic"})"}) {
    const auto coarse = test::cylinder_problem({.motion = motion});
    const auto fine = test::cylinder_problem({.segments = 64, .rings = 80, .motion = motion});
    const DeformResult rc = run(coarse), rf = run(fine);
    EXPECT_EQ(rc.integration->band_violations, 0) << motion;
    EXPECT_EQ(rf.integration->band_violations, 0) << motion;
    const double vc = std::abs(volume_change(*coarse, rc.positions)), vf = std::abs(volume_change(*fine, rf.positions));
    EXPECT_LT(vc, 2e-3) << motion;
    EXPECT_GT(vc / vf, 3.0) << motion;
    EXPECT_LT(vc / vf, 5.0) << motion;
  }
}

}  // namespace
}  // namespace vfsd
