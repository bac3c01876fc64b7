// Regularized Kelvinlets against the formulas of de Goes & James 2017 (baselines/kelvinlet.h) and the
// kelvinlet method behind the problem's contract (baselines/kelvinlet_deformer.h).
#include "baselines/kelvinlet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "baselines/kelvinlet_deformer.h"
#include "core/errors.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

using Field = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

/// Central-difference Jacobian J_ij = ∂u_i/∂x_j with step h (error O(h²)).
Eigen::Matrix3d jacobian(const Field& u, const Eigen::Vector3d& x, double h) {
  Eigen::Matrix3d J;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[j] = h;
    J.col(j) = (u(x + e) - u(x - e)) / (2.0 * h);
  }
  return J;
}

const std::vector<Eigen::Vector3d>& sample_points() {
  static const std::vector<Eigen::Vector3d> pts = {
      {0.3, -0.2, 0.1}, {1.0, 0.5, -0.7}, {-2.0, 1.5, 0.4}, {0.05, 0.02, -0.03}, {3.0, -4.0, 2.0}};
  return pts;
}

TEST(Kelvinlet, GrabCentreValueIsTheClosedForm) {
  for (double nu : {0.0, 0.3, 0.5}) {
    const KelvinletMaterial m = KelvinletMaterial::from(2.5, nu);
    EXPECT_NEAR(m.a, 1.0 / (4.0 * std::numbers::pi * 2.5), 1e-16);
    EXPECT_NEAR(m.b, m.a / (4.0 * (1.0 - nu)), 1e-16);
    const Eigen::Vector3d f(0.3, -1.2, 0.7);
    const double eps = 0.37;
    // u_ε(0) = [(a − b)/ε + a ε²/(2ε³)] f = (3a − 2b)/(2ε) f.
    const Eigen::Vector3d u0 = kelvinlet_grab(Eigen::Vector3d::Zero(), f, eps, m);
    EXPECT_LE((u0 - (3.0 * m.a - 2.0 * m.b) / (2.0 * eps) * f).norm(), 1e-14 * f.norm() / eps) << nu;
  }
}

TEST(Kelvinlet, NormalisedBrushesMoveTheCentreByTheDesiredDisplacement) {
  const Eigen::Vector3d delta(0.2, -0.1, 0.05);
  for (double nu : {0.3, 0.5}) {
    const KelvinletMaterial m = KelvinletMaterial::from(1.0, nu);
    for (double eps2 : {0.0, 1.3}) {
      const Eigen::Vector3d u0 = grab_brush(Eigen::Vector3d::Zero(), delta, 0.4, eps2, m);
      EXPECT_LE((u0 - delta).norm(), 1e-14) << nu << " " << eps2;
      // The force-scaled formula: f = 2ε Δ/(3a − 2b) for one radius.
      if (eps2 == 0.0) {
        const Eigen::Vector3d f = 2.0 * 0.4 * delta / (3.0 * m.a - 2.0 * m.b);
        const Eigen::Vector3d x(0.7, 0.1, -0.3);
        EXPECT_LE((grab_brush(x, delta, 0.4, 0.0, m) - kelvinlet_grab(x, f, 0.4, m)).norm(), 1e-14);
      }
    }
    EXPECT_NEAR(twist_brush_profile(0.0, 0.4, 0.0), 1.0, 1e-14);
    EXPECT_NEAR(twist_brush_profile(0.0, 0.4, 1.3), 1.0, 1e-14);
  }
}

// The grab is the regularized Kelvin state: μΔu + μ/(1−2ν) ∇(∇·u) = −ρ_ε f, ρ_ε = 15ε⁴/(8π r_ε⁷).
// Second derivatives by central differences of the closed-form Jacobian (h = 1e-3 ε, error ~1e-6).
TEST(Kelvinlet, GrabSolvesTheRegularizedElastostaticEquation) {
  const double mu = 1.7, nu = 0.3, eps = 0.5;
  const KelvinletMaterial m = KelvinletMaterial::from(mu, nu);
  const Eigen::Vector3d f(0.4, -0.9, 1.1);
  const Field u = [&](const Eigen::Vector3d& x) { return kelvinlet_grab(x, f, eps, m); };
  const double h = 1e-3 * eps;
  for (const auto& x : sample_points()) {
    // Laplacian and grad-div from second differences of u.
    Eigen::Vector3d lap = Eigen::Vector3d::Zero(), grad_div = Eigen::Vector3d::Zero();
    const auto div = [&](const Eigen::Vector3d& y) { return jacobian(u, y, h).trace(); };
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[j] = h;
      lap += (u(x + e) - 2.0 * u(x) + u(x - e)) / (h * h);
      grad_div[j] = (div(x + e) - div(x - e)) / (2.0 * h);
    }
    const double re = std::sqrt(x.squaredNorm() + eps * eps);
    const Eigen::Vector3d load = 15.0 * std::pow(eps, 4) / (8.0 * std::numbers::pi * std::pow(re, 7)) * f;
    const Eigen::Vector3d residual = mu * lap + mu / (1.0 - 2.0 * nu) * grad_div + load;
    const double scale = (mu * lap).norm() + load.norm() + 1e-3 * f.norm() / std::pow(re, 3);
    EXPECT_LE(residual.norm(), 1e-5 * scale) << x.transpose() << ": residual " << residual.transpose();
  }
}

// ∇·u = (2b − a)(1/r_ε³ + 3ε²/(2 r_ε⁵))(r·f): zero to rounding for ν = ½, the closed form otherwise.
TEST(Kelvinlet, GrabDivergenceVanishesAtHalfPoissonRatio) {
  const double eps = 0.5, h = 1e-4;
  const Eigen::Vector3d f(0.4, -0.9, 1.1);
  for (double nu : {0.5, 0.2}) {
    const KelvinletMaterial m = KelvinletMaterial::from(1.0, nu);
    for (double eps2 : {0.0, 2.0}) {
      const Field u = [&](const Eigen::Vector3d& x) {
        return eps2 > 0.0 ? grab_brush(x, f, eps, eps2, m) : kelvinlet_grab(x, f, eps, m);
      };
      for (const auto& x : sample_points()) {
        const Eigen::Matrix3d J = jacobian(u, x, h);
        const double div = J.trace();
        // Central differences of a smooth field on this scale: |error| ≤ ~h²|u'''| ≪ 1e-7 |∇u|.
        const double tol = 1e-7 * J.norm();
        if (nu == 0.5) {
          EXPECT_LE(std::abs(div), tol) << x.transpose() << " eps2 " << eps2;
        } else if (eps2 == 0.0) {
          const double re = std::sqrt(x.squaredNorm() + eps * eps);
          const double expected =
              (2.0 * m.b - m.a) * (1.0 / std::pow(re, 3) + 1.5 * eps * eps / std::pow(re, 5)) * x.dot(f);
          EXPECT_NEAR(div, expected, tol) << x.transpose();
          EXPECT_GT(std::abs(div), 100.0 * tol) << x.transpose();  // compressible: the check can fail
        }
      }
    }
  }
}

TEST(Kelvinlet, TwistIsTheTorqueFormulaARotationAtTheCentreAndDivergenceFree) {
  const double eps = 0.6;
  const KelvinletMaterial m = KelvinletMaterial::from(1.0, 0.5);
  const Eigen::Vector3d omega(0.1, 0.25, -0.2);
  // Normalised brush = the torque formula with q = −2ε³ω/(5a).
  const Eigen::Vector3d q = -2.0 * std::pow(eps, 3) * omega / (5.0 * m.a);
  for (const auto& x : sample_points())
    EXPECT_LE((twist_brush(x, omega, eps, 0.0) - kelvinlet_twist(x, q, eps, m)).norm(), 1e-14 * (1.0 + x.norm()));
  for (double eps2 : {0.0, 1.5}) {
    const Field u = [&](const Eigen::Vector3d& x) { return twist_brush(x, omega, eps, eps2); };
    Eigen::Matrix3d cross;
    cross << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
    EXPECT_LE((jacobian(u, Eigen::Vector3d::Zero(), 1e-5) - cross).norm(), 1e-8) << eps2;
    for (const auto& x : sample_points()) EXPECT_LE(std::abs(jacobian(u, x, 1e-4).trace()), 1e-9) << x.transpose();
  }
}

TEST(Kelvinlet, MaterialRejectsBadConstants) {
  EXPECT_THROW(KelvinletMaterial::from(0.0, 0.5), InvalidInput);
  EXPECT_THROW(KelvinletMaterial::from(1.0, 0.6), InvalidInput);
  EXPECT_THROW(KelvinletMaterial::from(1.0, -0.1), InvalidInput);
  EXPECT_THROW(KelvinletMaterial::from(std::nan(""), 0.5), InvalidInput);
}

// ---- the method ----

TEST(KelvinletDeformer, BrushCentreFollowsTheHandleMotionExactly) {
  for (const char* motion : {R"({"type":"rotate","axis":[1,0,0],"angle_deg":90})",
                             R"({"type":"translate","offset":[0.3,0.2,0.5]})"}) {
    const auto p = test::cylinder_problem({.motion = motion});
    KelvinletDeformer d({.mode = KelvinletMode::Brush});
    d.prepare(p);
    for (double amount : {0.3, 1.0}) {
      const Eigen::Vector3d c = d.centre();
      const Eigen::Vector3d expected = p->motion.scaled(amount).apply(c);
      EXPECT_LE((d.brush_map(c, amount) - expected).norm(), 1e-12 * p->bbox_diagonal) << motion << " " << amount;
    }
  }
}

// Anchored: every inner polygon point ends on T_λ, every outer one at rest (the force solves meet them).
TEST(KelvinletDeformer, AnchoredMeetsBothBoundaryPolygons) {
  for (const char* motion : {R"({"type":"rotate","axis":[1,0,0],"angle_deg":90})", R"({"type":"twist","angle_deg":90})",
                             R"({"type":"translate","offset":[0.3,0.2,0.5]})"}) {
    const auto p = test::cylinder_problem({.motion = motion});
    KelvinletDeformer d;
    EXPECT_EQ(d.method(), "kelvinlet");
    d.prepare(p);
    const RigidMotion m = p->motion.scaled(0.8);
    for (const auto& q : p->boundaries.inner.points())
      EXPECT_LE((d.brush_map(q, 0.8) - m.apply(q)).norm(), 1e-9 * p->bbox_diagonal) << motion;
    for (const auto& q : p->boundaries.outer.points())
      EXPECT_LE((d.brush_map(q, 0.8) - q).norm(), 1e-9 * p->bbox_diagonal) << motion;
    // Between the points the seams are small but not zero (the brush is a sum of smooth bumps).
    d.deform(0.8);
    EXPECT_LT(d.gap_inner(), 0.05) << motion;
    EXPECT_LT(d.drift_outer(), 0.05) << motion;
  }
}

// Near the brush the step map is first-order rigid, and with ν = ½ its Jacobian has det 1 + O(λ²):
// at λ = 1e-3 |det − 1| stays far below the first-order term a compressible ν gives.
TEST(KelvinletDeformer, SmallAmountIsVolumePreservingToFirstOrder) {
  const auto p = test::cylinder_problem();
  const double amount = 1e-3;
  double worst_half = 0.0, worst_compressible = 0.0;
  for (double nu : {0.5, 0.2}) {
    KelvinletDeformer d({.mode = KelvinletMode::Brush, .poisson_ratio = nu});
    d.prepare(p);
    const Field map = [&](const Eigen::Vector3d& x) { return d.brush_map(x, amount); };
    for (int v = 0; v < p->rest.num_vertices(); v += 7) {
      if (p->regions.labels[v] != Region::Support) continue;
      const double det = jacobian(map, p->rest.V.row(v).transpose(), 1e-4).determinant();
      (nu == 0.5 ? worst_half : worst_compressible) =
          std::max(nu == 0.5 ? worst_half : worst_compressible, std::abs(det - 1.0));
    }
  }
  EXPECT_LE(worst_half, 1e-5);  // O(λ²) ~ 1e-6 plus differencing error ~1e-8
  EXPECT_GT(worst_compressible, 1e-4);  // ν = 0.2: O(λ) ~ 1e-3
}

TEST(KelvinletDeformer, ContractStepsAndSeamsAreReported) {
  const auto p = test::cylinder_problem();
  KelvinletDeformer d({.mode = KelvinletMode::Brush, .steps = 8});
  EXPECT_EQ(d.method(), "kelvinlet-brush");
  d.prepare(p);
  EXPECT_GT(d.epsilon1(), 0.0);
  EXPECT_GT(d.epsilon2(), d.epsilon1());
  const DeformResult r = d.deform(1.0);
  const RigidMotion motion = p->motion;
  int moved = 0;
  for (int v = 0; v < p->rest.num_vertices(); ++v) {
    if (p->regions.is_rigid(v))
      ASSERT_LE((r.positions.row(v).transpose() - motion.apply(p->rest.V.row(v).transpose())).norm(),
                1e-12 * p->bbox_diagonal);
    else if (p->regions.labels[v] == Region::Support)
      moved += (r.positions.row(v) - p->rest.V.row(v)).norm() > 1e-6 * p->bbox_diagonal;
    else
      ASSERT_TRUE((r.positions.row(v).array() == p->rest.V.row(v).array()).all()) << v;
  }
  EXPECT_EQ(moved, p->regions.count(Region::Support));
  EXPECT_TRUE(std::isfinite(d.gap_inner()) && d.gap_inner() >= 0.0);
  EXPECT_TRUE(std::isfinite(d.drift_outer()) && d.drift_outer() >= 0.0);
  bool steps_reported = false;
  for (const auto& [key, value] : d.backend_info())
    if (key == "kelvinlet_steps") steps_reported = value == "8";
  EXPECT_TRUE(steps_reported);
  // More steps converge: 64 and 128 steps agree better than 8 and 128.
  const auto brush_at = [&](int steps) {
    KelvinletDeformer k({.mode = KelvinletMode::Brush, .steps = steps});
    k.prepare(p);
    return k.deform(1.0).positions;
  };
  const Positions fine = brush_at(128);
  EXPECT_LT((brush_at(64) - fine).norm(), 0.6 * (brush_at(8) - fine).norm());
  EXPECT_TRUE((d.deform(0.0).positions.array() == p->rest.V.array()).all());
}

TEST(KelvinletDeformer, BadSettingsAndDeformBeforePrepareThrow) {
  EXPECT_THROW(KelvinletDeformer({.steps = 0}), InvalidInput);
  EXPECT_THROW(KelvinletDeformer({.poisson_ratio = 0.7}), InvalidInput);
  EXPECT_THROW(KelvinletDeformer({.scales = 3}), InvalidInput);
  EXPECT_THROW(KelvinletDeformer({.radius_scale = 0.0}), InvalidInput);
  KelvinletDeformer d;
  EXPECT_THROW(d.deform(1.0), InvalidInput);
  EXPECT_THROW(d.prepare(nullptr), InvalidInput);
}

}  // namespace
}  // namespace vfsd
