// The central boundary (docs/method.md §4j): the two-stage field is divergence-free and C¹ across the
// central tube, the deformation equals the world field's flow, and Fig. 8's box bent past the angle the
// pre-flight refuses runs with a central boundary, preserving volume (new self-intersections remain: §4j).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/errors.h"
#include "deform/central_boundary.h"
#include "deform/preflight.h"
#include "deform/problem_field.h"
#include "deform/vfsd_front.h"
#include "deform/reference_error.h"
#include "deform/vfsd_deformer.h"
#include "metrics/volume.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace vfsd {
namespace {

// An 8-point square loop of the unit box section at height z.
std::string square(double z) {
  std::string s = "[";
  const double xy[8][2] = {{0, 0}, {0.5, 0}, {1, 0}, {1, 0.5}, {1, 1}, {0.5, 1}, {0, 1}, {0, 0.5}};
  for (int i = 0; i < 8; ++i)
    s += (i ? "," : "") + std::string("[") + std::to_string(xy[i][0]) + "," + std::to_string(xy[i][1]) + "," +
         std::to_string(z) + "]";
  return s + "]";
}

// Fig. 8's box (paper_figures/scenes/substitute_fig8_box_close.json): inner loop at z = 2.5, outer at 1.5,
// bent about the x-axis through the joint (0.5, 0.5, 2); with a central loop at z = 2 when `central`.
std::string fig8_box(double angle_deg, bool central, int nz = 64) {
  std::string c = central ? R"(,"central":{"points":)" + square(2.0) + R"(,"threshold":0.05})" : "";
  return R"({"name":"fig8_box","mesh":"builtin:box?size_x=1&size_y=1&size_z=4&nx=16&ny=16&nz=)" + std::to_string(nz) +
         R"(","boundaries":{"k":2,"inner":{"points":)" + square(2.5) + R"(,"threshold":0.05},"outer":{"points":)" +
         square(1.5) + R"(,"threshold":0.05})" + c +
         R"(},"handle":{"knob":[0.5,0.5,4],"joint":[0.5,0.5,2.0]},"motion":{"type":"rotate","axis":[1,0,0],"angle_deg":)" +
         std::to_string(angle_deg) + R"(},"integration":{"method":"dopri5","tolerance":1e-7}})";
}

std::shared_ptr<Problem> problem(double angle_deg, bool central, int nz = 64) {
  return build_problem(parse_scenario(fig8_box(angle_deg, central, nz), ""));
}

// The angle of the tests: refused today from about 80° (checked below), run with the central boundary
// (which itself is refused from about 90°: its stages' tubes then touch).
constexpr double kAngle = 85.0;

TEST(CentralBoundary, StagesSplitTheSupport) {
  auto P = problem(kAngle, true);
  ASSERT_NE(P->central, nullptr);
  const CentralStages& c = *P->central;
  const int n1 = c.inner_stage->regions.count(Region::Support), nc = static_cast<int>(c.central_band.size()),
            n2 = c.outer_stage->regions.count(Region::Support);
  EXPECT_GT(n1, 0);
  EXPECT_GT(nc, 0);
  EXPECT_GT(n2, 0);
  EXPECT_EQ(n1 + nc + n2, P->regions.count(Region::Support));
  // The box is symmetric about z = 2: both stages fail at the same relative angle, so α = 1/2.
  EXPECT_TRUE(c.fraction_chosen);
  EXPECT_NEAR(c.fraction, 0.5, 1e-12);
}

TEST(CentralBoundary, RefusedWithoutRunsWith) {
  // Today: the pre-flight refuses the 85° bend (the tubes would touch), and says a central boundary helps.
  {
    VfsdDeformer d;
    d.prepare(problem(kAngle, false));
    try {
      d.deform(1.0);
      FAIL() << "expected a pre-flight refusal";
    } catch (const InvalidInput& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("pre-flight"), std::string::npos) << what;
      EXPECT_NE(what.find("central boundary"), std::string::npos) << what;
    }
  }
  // With the central boundary both stages pass and the deformation preserves volume: |ΔV/V| below 5e-3
  // (measured −2.0e-3; the two-boundary 75° bend of this mesh has +3.0e-3, the discrete O(h²) error, §0.5).
  // New self-intersections are NOT absent (measured 645 pairs here; the squeezed support also meets the
  // static part from λ = 0.905): the stage images C∘φ_A(S₁) and φ_B(S₂) are not one diffeomorphism's
  // image (docs/method.md §4j Claim 4), so nothing about them is asserted.
  auto P = problem(kAngle, true);
  VfsdDeformer d;
  d.prepare(P);
  const DeformResult r = d.deform(1.0);
  EXPECT_TRUE(d.last_preflight().ok);
  ASSERT_TRUE(r.integration.has_value());
  EXPECT_EQ(r.integration->band_violations, 0);
  const VolumeMetrics vol = evaluate_volume(P->rest, r.positions);
  ASSERT_TRUE(vol.change_pct.has_value()) << vol.null_reason;
  EXPECT_LT(std::abs(*vol.change_pct) / 100.0, 5e-3) << *vol.change_pct << " %";
  // The handle ends at T_1, the central band at C_1 = T_{α}, O ∪ Fx at rest.
  const RigidMotion C = central_motion(*P, 1.0);
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    const Eigen::Vector3d x = P->rest.V.row(v).transpose(), y = r.positions.row(v).transpose();
    const Region L = P->regions.labels[v];
    if (P->regions.is_rigid(v)) {
      EXPECT_LT((y - P->motion.apply(x)).norm(), 1e-12) << v;
    }
    if (L == Region::OuterBand || L == Region::Fixed) {
      EXPECT_EQ(y, x) << v;
    }
  }
  for (int v : P->central->central_band)
    EXPECT_LT((r.positions.row(v).transpose() - C.apply(P->rest.V.row(v).transpose())).norm(), 1e-12) << v;
  // The report names the central boundary.
  const auto info = d.backend_info();
  EXPECT_NE(std::find_if(info.begin(), info.end(), [](const auto& kv) { return kv.first == "central_boundary"; }),
            info.end());
}

TEST(CentralBoundary, DeformationIsTheWorldFlow) {
  // The deformer integrates stage A in the central polygon's frame and carries it by C; the reference
  // integrates the world field u = ω_C + R_C v_A(C⁻¹x) with RK4. Both agree to the integration accuracy.
  auto P = problem(kAngle, true, 32);
  VfsdDeformer d;
  d.prepare(P);
  const DeformResult r = d.deform(1.0);
  const ReferenceError e = vfsd_reference_error(*P, 1.0, r.positions, {.samples = 200, .rk4_steps = 400});
  EXPECT_GT(e.samples, 100);
  EXPECT_LT(e.max_relative, 5e-5);  // measured 1.1e-5 at 75° on the 64-ring box (1000 RK4 steps, all vertices)
}

TEST(CentralBoundary, DivergenceFreeOnBothSidesAndInsideTheTube) {
  auto P = problem(kAngle, true);
  const CentralField u = make_central_field(*P, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.2, 1.2), Z(1.3, 2.7), T(0.0, 1.0);
  const double h = 1e-5;
  int inside = 0, tested = 0;
  std::vector<double> fd;
  double trace_worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d x(U(rng), U(rng), Z(rng));
    const double t = T(rng);
    for (CentralSide side : {CentralSide::Inner, CentralSide::Outer}) {
      const Eigen::Vector3d v = u.velocity(x, t, side);
      if (!v.allFinite()) continue;
      const Eigen::Matrix3d J = u.jacobian(x, t, side);
      trace_worst = std::max(trace_worst, std::abs(J.trace()) / std::max(1.0, J.norm()));
      double div = 0.0;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[k] = h;
        div += (u.velocity(x + e, t, side)[k] - u.velocity(x - e, t, side)[k]) / (2 * h);
      }
      fd.push_back(std::abs(div) / std::max(1.0, J.norm()));
      inside += u.central_delta(x, t) <= 0.0;
      ++tested;
    }
  }
  ASSERT_GT(tested, 5000);
  EXPECT_GT(inside, 50);  // points inside the moving central tube were among them
  EXPECT_LT(trace_worst, 1e-9);
  // Finite differences straddle the segments' end-cap planes (v is only Lipschitz there, §6.6): the 99th
  // percentile, and the worst bounded by the C^{1,1} kink.
  std::sort(fd.begin(), fd.end());
  EXPECT_LT(fd[fd.size() * 99 / 100], 1e-6);
  EXPECT_LT(fd.back(), 1e-2);
}

TEST(CentralBoundary, ContinuouslyDifferentiableAcrossTheCentralTube) {
  // Points on the moving central tube's surface {δ_c = 0}: on each side, u and J_u approach the rigid
  // field ω_C of the tube's inside (J = [ω]×) as the distance ε from the surface shrinks.
  auto P = problem(kAngle, true);
  const CentralField u = make_central_field(*P, 1.0);
  const Eigen::Vector3d omega = u.central_motion().angle * u.central_motion().axis;
  Eigen::Matrix3d W;
  W << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
  const auto& pts = P->central->boundary.points;
  const double t = 0.6;
  int checked = 0;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    const Eigen::Vector3d mid0 = 0.5 * (pts[j] + pts[(j + 1) % pts.size()]);
    for (double dir : {-1.0, 1.0}) {  // below (stage B's side) and above (stage A's side) the loop
      const CentralSide side = dir > 0 ? CentralSide::Inner : CentralSide::Outer;
      const Eigen::Vector3d n0 = (Eigen::Vector3d(0, 0, dir) + 0.3 * (mid0 - Eigen::Vector3d(0.5, 0.5, 2.0))).normalized();
      const RigidMotion& C = u.central_motion();
      const Eigen::Vector3d mid = C.apply(mid0, t), n = C.rotation_at(t) * n0;
      double lo = 0.0, hi = 0.3;  // bisect δ_c = 0 along the ray
      for (int it = 0; it < 100; ++it) ((u.central_delta(mid + 0.5 * (lo + hi) * n, t) <= 0.0) ? lo : hi) = 0.5 * (lo + hi);
      const Eigen::Vector3d s = mid + hi * n;
      double prev_v = INFINITY, prev_j = INFINITY;
      for (double eps : {1e-2, 1e-3, 1e-4}) {
        const Eigen::Vector3d out = s + eps * n, in = s - eps * n;
        ASSERT_GT(u.central_delta(out, t), 0.0);
        ASSERT_LE(u.central_delta(in, t), 0.0);
        // Inside the tube both sides' formulas are the rigid ω_C exactly.
        EXPECT_LT((u.velocity(in, t, side) - u.central_velocity(in)).norm(), 1e-12);
        EXPECT_LT((u.jacobian(in, t, side) - W).norm(), 1e-12);
        const double jv = (u.velocity(out, t, side) - u.central_velocity(out)).norm();
        const double jj = (u.jacobian(out, t, side) - W).norm();
        // Jumps of v vanish like ε² and of J_v like ε (two vanishing derivatives of b, §4c); stage A's side is
        // O(ε⁵), O(ε³). The constants grow with 1/gap³ (measured on stage B's side at t = 0.6: |Δv| = 62–224 ε²,
        // |ΔJ| = 124–452 ε over the segments). Asserted: the orders (a decade shrinks Δv ≥ 80-fold, ΔJ ≥ 8-fold)
        // and, at ε = 1e-4, |Δv| < 1e-5 and |ΔJ| < 0.1 (|ω_C| = 0.74 rad per unit time).
        if (eps < 2e-4) {
          EXPECT_LT(jv, 1e-5) << "segment " << j << " side " << dir;
          EXPECT_LT(jj, 0.1) << "segment " << j << " side " << dir;
        }
        if (std::isfinite(prev_v)) {
          EXPECT_LT(jv, prev_v / 80.0 + 1e-13);
          EXPECT_LT(jj, prev_j / 8.0 + 1e-13);
        }
        prev_v = jv;
        prev_j = jj;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 8 * 2 * 3);
}

TEST(CentralBoundary, AtEightyFiveDegreesTheInnerAndOuterTubesOverlapWhateverTheSplit) {
  // docs/method.md §4j Claim 5: at 85° the inner polygon under T_1 comes closer to the outer one than
  // t_i + t_o, so the tubes of radius t (inside the smoothed-distance tubes, d ≤ the true distance) overlap
  // at t = 1. The split ends its inner tube where the single problem's does (C_λ ∘ A_λ = T_λ) and keeps the
  // outer one, so the overlap stays whatever the central boundary does.
  auto P = problem(kAngle, true);
  const Boundaries& b = P->boundaries;
  const PreflightReport single = preflight_tubes(b.inner, b.params.t_inner, b.outer, b.params.t_outer, P->motion);
  EXPECT_FALSE(single.ok);
  EXPECT_EQ(single.time_of_min_gap, 1.0);
  EXPECT_LT(single.min_gap, b.params.t_inner + b.params.t_outer);  // measured 0.0617 against 0.1
  for (double amount : {0.3, 0.7, 1.0}) {
    const RigidMotion A = central_stage_inner_motion(*P, amount), C = central_motion(*P, amount);
    const RigidMotion T = P->motion.scaled(amount);
    for (const Eigen::Vector3d& x : b.inner.points())
      EXPECT_LT((C.apply(A.apply(x)) - T.apply(x)).norm(), 1e-12) << "amount " << amount;
  }
}

TEST(CentralBoundary, BadCentralBoundaryRefused) {
  // A central loop outside the support (above the inner one) does not split it.
  std::string text = fig8_box(kAngle, false);
  const std::string at = R"(,"outer":)";
  text.insert(text.find(at), R"(,"central":{"points":)" + square(3.0) + R"(,"threshold":0.05})");
  try {
    build_problem(parse_scenario(text, ""));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("central"), std::string::npos) << e.what();
  }
  // A given fraction out of (0, 1) is refused by the parser.
  std::string f = fig8_box(kAngle, true);
  f.insert(f.find(R"(},"handle")"), R"(,"central_fraction":1.5)");
  EXPECT_THROW(parse_scenario(f, ""), InvalidInput);
}

TEST(CentralBoundary, OneFieldComputationsAndOtherBackendsRefuse) {
  auto P = problem(kAngle, true, 32);
  // A backend front that does not integrate the stages (the GLSL deformer's) refuses at prepare().
  VfsdFront glsl_like("vfsd (glsl)", true, false);
  try {
    glsl_like.prepare(P);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("central boundary"), std::string::npos) << e.what();
  }
  // One field (refinement, Jacobian normals, space map) cannot move it.
  EXPECT_THROW(make_vfsd_field(*P, 1.0), InvalidInput);
  // The stages' own fields can.
  EXPECT_NO_THROW(make_central_field(*P, 1.0));
}

}  // namespace
}  // namespace vfsd
