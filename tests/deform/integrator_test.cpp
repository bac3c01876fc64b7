// docs/method.md §8 items 19 and 24: RK4 convergence order, DOPRI5 accuracy, reversibility.
#include "deform/integrator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "field/deformation_field.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

DeformationField cylinder_field(const Problem& P, double amount = 1.0) {
  const RigidMotion m = P.motion.scaled(amount);
  return DeformationField(P.boundaries.inner, P.boundaries.outer, P.boundaries.params, m, MotionField::from_motion(m));
}

TEST(Integrator, Rk4ConvergesAtFourthOrderOnLinearOde) {
  // dx/dt = A x with A skew + diagonal: exact solution exp(At) x0 via the closed form of each part.
  const auto v = [](const Eigen::Vector3d& x, double t) { return Eigen::Vector3d(-x.y(), x.x(), -0.5 * x.z() * t); };
  const Eigen::Vector3d x0(1, 0, 1);
  const Eigen::Vector3d exact(std::cos(1.0), std::sin(1.0), std::exp(-0.25));
  double prev = 0;
  for (int n : {5, 10, 20, 40}) {
    const double err = (integrate_rk4(v, x0, 0, 1, n) - exact).norm();
    if (prev > 0) {
      EXPECT_GT(prev / err, 13.0) << n;  // 16× per halving of h, allowing pre-asymptotic slack
      EXPECT_LT(prev / err, 19.0) << n;
    }
    prev = err;
  }
}

TEST(Integrator, Rk4ConvergesOnTheCylinderBend) {
  // docs/method.md §4h: max error against RK4(800) falls ~16× per doubling once asymptotic (60° bend).
  const auto P = test::cylinder_problem({.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":60})"});
  const DeformationField f = cylinder_field(*P);
  const auto v = [&](const Eigen::Vector3d& x, double t) { return f.velocity(x, t); };
  const auto support = P->regions.vertices(Region::Support);
  std::vector<Eigen::Vector3d> ref;
  for (size_t i = 0; i < support.size(); i += 7) ref.push_back(integrate_rk4(v, P->rest.V.row(support[i]).transpose(), 0, 1, 800));
  auto max_err = [&](int n) {
    double e = 0;
    for (size_t i = 0, k = 0; i < support.size(); i += 7, ++k)
      e = std::max(e, (integrate_rk4(v, P->rest.V.row(support[i]).transpose(), 0, 1, n) - ref[k]).norm());
    return e;
  };
  // The field is only Lipschitz across the segments' end-cap planes (docs/method.md §0.6), so the worst path
  // line converges at about second order, not RK4's fourth (docs/method.md §4h).
  // Measured here: e25/e50 = 2.7, e50/e100 = 4.5, e100 ≈ 1e-6. The smooth ODE above shows the 16×.
  const double e25 = max_err(25), e50 = max_err(50), e100 = max_err(100);
  EXPECT_GT(e25 / e50, 2.0);
  EXPECT_GT(e50 / e100, 3.5);
  EXPECT_LT(e100, 1e-5);
}

TEST(Integrator, Dopri5MeetsItsToleranceOnTheCylinderBend) {
  const auto P = test::cylinder_problem();  // 90°
  const DeformationField f = cylinder_field(*P);
  const auto v = [&](const Eigen::Vector3d& x, double t) { return f.velocity(x, t); };
  const auto support = P->regions.vertices(Region::Support);
  for (double atol : {1e-5, 1e-7}) {
    IntegratorSettings s;
    s.atol = atol * P->bbox_diagonal;
    std::vector<double> errs;
    for (size_t i = 0; i < support.size(); ++i) {
      const Eigen::Vector3d x0 = P->rest.V.row(support[i]);
      errs.push_back((integrate_dopri5(v, x0, 0, 1, s) - integrate_rk4(v, x0, 0, 1, 2000)).norm());
    }
    std::sort(errs.begin(), errs.end());
    // docs/method.md §4h: the local controller gives global errors of 25–150·atol on the steepest path lines
    // (measured here: worst 114·atol at 1e-7, on the compressed side of the bend); typical ones are far
    // smaller. docs/method.md §8.24's "≤ 100·atol" holds for all but a few path lines.
    EXPECT_LT(errs.back(), 150 * s.atol) << "atol " << atol;
    EXPECT_LT(errs[errs.size() * 99 / 100], 100 * s.atol) << "atol " << atol;
    EXPECT_LT(errs[errs.size() / 2], 10 * s.atol) << "atol " << atol;
  }
}

TEST(Integrator, BackwardIntegrationReturnsToRest) {
  // docs/method.md §8.19: integrating −v(x, 1−t) from the deformed positions recovers the rest positions.
  const auto P = test::cylinder_problem();
  const DeformationField f = cylinder_field(*P);
  const auto fwd = [&](const Eigen::Vector3d& x, double t) { return f.velocity(x, t); };
  const auto bwd = [&](const Eigen::Vector3d& x, double t) { return Eigen::Vector3d(-f.velocity(x, 1.0 - t)); };
  // The backward flow expands what the bend compressed (≈50× on the inner side of the bend), so the
  // forward error is amplified: a tight tolerance keeps the round trip within 1e-6 (measured 8.6e-8).
  IntegratorSettings s;
  s.atol = 1e-11 * P->bbox_diagonal;
  double worst = 0;
  for (int v : P->regions.vertices(Region::Support)) {
    const Eigen::Vector3d x0 = P->rest.V.row(v);
    const Eigen::Vector3d back = integrate_dopri5(bwd, integrate_dopri5(fwd, x0, 0, 1, s), 0, 1, s);
    worst = std::max(worst, (back - x0).norm());
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(Integrator, FailsLoudlyBelowMinimumStep) {
  // A field with a finite-time blow-up cannot be integrated to t = 1.
  const auto v = [](const Eigen::Vector3d& x, double) { return Eigen::Vector3d(x.x() * x.x(), 0, 0); };
  IntegratorSettings s;
  s.atol = 1e-8;
  EXPECT_THROW(integrate_dopri5(v, Eigen::Vector3d(2, 0, 0), 0, 1, s), SolverFailure);
}

TEST(Integrator, SettingsAreValidated) {
  IntegratorSettings s;
  s.atol = 0;
  EXPECT_THROW(s.validate(), InvalidInput);
  s = {};
  s.rk4_steps = 0;
  EXPECT_THROW(s.validate(), InvalidInput);
  s = {};
  s.h_min = 1.0;
  EXPECT_THROW(s.validate(), InvalidInput);
}

}  // namespace
}  // namespace vfsd

namespace vfsd {
namespace {

TEST(Integrator, ElementaryFactorIsTheClampedPowerLaw) {
  // docs/method.md §4h: clamp(0.9·err^(−1/5), 0.2, 5) without pow, within 4 ulp over 20 decades, exact at the
  // clamps. It is the factor of a first accepted step (no history) and, capped at 1, of a rejection.
  const auto first_accepted = [](double err) { return dopri5::next_step_factor(true, dopri5::inv_fifth_root(err), 0.1, 0.0, 1.0, 5.0); };
  double worst = 0;
  for (double lg = -12; lg <= 8; lg += 0.001) {
    const double err = std::pow(10.0, lg);
    const double ref = std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
    const double got = err <= 1.0 ? first_accepted(err)
                                  : dopri5::next_step_factor(false, dopri5::inv_fifth_root(err), 0.1, 0.0, 1.0, 5.0);
    worst = std::max(worst, std::abs(got - ref) / ref);
  }
  EXPECT_LT(worst, 4 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(first_accepted(0.0), 5.0);
  EXPECT_EQ(dopri5::next_step_factor(false, dopri5::inv_fifth_root(1e300), 0.1, 0.0, 1.0, 5.0), 0.2);
  EXPECT_NEAR(first_accepted(1.0), 0.9, 1e-15);
}

TEST(Integrator, PredictiveFactorFollowsTheErrorTrend) {
  using dopri5::inv_fifth_root, dopri5::next_step_factor;
  // The same step, the same error as the previous one: the prediction is the elementary factor.
  const double y = inv_fifth_root(0.5);
  EXPECT_NEAR(next_step_factor(true, y, 0.1, 0.1, y, 5.0), 0.9 * std::pow(0.5, -0.2), 1e-14);
  // The error grew 2× over an unchanged step: predicts a further rise, 0.9·0.25^(1/5)·... < elementary.
  const double y_prev = inv_fifth_root(0.25);
  EXPECT_NEAR(next_step_factor(true, y, 0.1, 0.1, y_prev, 5.0), 0.9 * std::pow(0.25, 0.2) * std::pow(0.5, -0.4), 1e-14);
  // The history keeps err_acc ≥ 1e-2, so a tiny previous error does not shrink the next step to nothing;
  // a rejection caps the growth of the next accepted step at 1.
  dopri5::StepHistory history;
  dopri5::record_step(true, 0.1, inv_fifth_root(1e-6), history.h_acc, history.y_acc, history.cap);
  EXPECT_EQ(history.h_acc, 0.1);
  EXPECT_NEAR(history.y_acc, std::pow(1e-2, -0.2), 1e-14);
  EXPECT_NEAR(next_step_factor(true, y, 0.1, history.h_acc, history.y_acc, history.cap),
              0.9 * std::pow(1e-2, 0.2) * std::pow(0.5, -0.4), 1e-14);
  dopri5::record_step(false, 0.2, inv_fifth_root(3.0), history.h_acc, history.y_acc, history.cap);
  EXPECT_EQ(history.h_acc, 0.1);  // a rejection does not change the accepted history
  EXPECT_EQ(history.cap, 1.0);
  EXPECT_EQ(next_step_factor(true, inv_fifth_root(1e-3), 0.1, 0.0, 1.0, history.cap), 1.0);
}

TEST(Integrator, PredictiveControllerRejectsLessOnASteepeningField) {
  // v = sin(1/(1.08 − t)): the step must shrink steadily. The elementary controller (docs/method.md §4h, written
  // out here as the yardstick) grows the step after each success and is rejected often; the
  // predictive one follows the trend. Measured: 14 against 6 rejections, 49 against 52 accepted.
  const auto v = [](const Eigen::Vector3d&, double t) { return Eigen::Vector3d(std::sin(1.0 / (1.08 - t)), 0, 0); };
  IntegratorSettings s;
  s.atol = 1e-9;
  PathStats predictive;
  const Eigen::Vector3d x = integrate_dopri5(v, Eigen::Vector3d::Zero(), 0, 1, s, &predictive);
  using namespace dopri5;
  double t = 0, h = s.h_initial;
  Eigen::Vector3d xe = Eigen::Vector3d::Zero();
  int accepted = 0, rejected = 0;
  while (t < 1) {
    h = std::min(h, 1 - t);
    const double ti[] = {t, t + c2 * h, t + c3 * h, t + c4 * h, t + c5 * h, t + h};
    double k[6];
    for (int i = 0; i < 6; ++i) k[i] = std::sin(1.0 / (1.08 - ti[i]));
    const double step = h * (b1 * k[0] + b3 * k[2] + b4 * k[3] + b5 * k[4] + b6 * k[5]);
    const double err = std::abs(h * (e1 * k[0] + e3 * k[2] + e4 * k[3] + e5 * k[4] + (e6 + e7) * k[5])) / s.atol;
    const double elementary = std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
    if (err <= 1) {
      ++accepted, t += h, xe.x() += step;
      h = std::min(h * elementary, s.h_max);
    } else {
      ++rejected, h *= std::min(elementary, 1.0);
    }
  }
  EXPECT_LE(3 * predictive.rejected, 2 * rejected);  // measured 6 against 14
  EXPECT_LE(predictive.accepted + predictive.rejected, accepted + rejected);
  // Both meet the tolerance: the two results agree within 20 atol (measured 3.6e-11).
  EXPECT_NEAR(x.x(), xe.x(), 2e-8);
}

}  // namespace
}  // namespace vfsd
