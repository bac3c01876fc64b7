// Normals from the Jacobian (deform/jacobian_normals.h) against closed forms: the bent cylinder's handle and
// the inner tube, where the flow is the rigid motion itself (b = 1), and against finite differences of the
// flow on the support.
#include "deform/jacobian_normals.h"

#include <gtest/gtest.h>

#include <cmath>

#include "deform/problem_field.h"
#include "field/deformation_field.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// The analytic outward normal of the rest cylinder (R = 1, axis z) at a side-wall point.
Eigen::Vector3d radial(const Eigen::Vector3d& x) { return Eigen::Vector3d(x.x(), x.y(), 0.0).normalized(); }

TEST(JacobianNormals, FlowInTheInnerTubeTransportsTheCylinderNormalByTheRotation) {
  // Inside the inner tube b = 1, so the flow is T_t and F = R: the variational equation (integrated, not
  // closed form) must carry the analytic normal of the cylinder to R n, the normal of the bent cylinder.
  const auto P = test::cylinder_problem();  // 90° about x
  const Eigen::Matrix3d R = P->motion.rotation_at(1.0);
  Positions pts(0, 3);
  std::vector<Region> labels;
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    if (P->regions.labels[v] != Region::InnerBand) continue;
    const Eigen::Vector3d x = P->rest.V.row(v);
    if (std::abs(std::hypot(x.x(), x.y()) - 1.0) > 1e-9) continue;  // side wall only
    pts.conservativeResize(pts.rows() + 1, 3);
    pts.row(pts.rows() - 1) = x.transpose();
    labels.push_back(Region::Support);  // integrate the flow there instead of applying R
  }
  ASSERT_GT(pts.rows(), 10);
  const std::vector<Eigen::Matrix3d> F = deformation_gradients(*P, P->motion, pts, labels);
  Positions n(pts.rows(), 3);
  for (int i = 0; i < pts.rows(); ++i) n.row(i) = radial(pts.row(i).transpose()).transpose();
  const Positions t = transport_normals(F, n);
  double worst = 0.0;
  for (int i = 0; i < pts.rows(); ++i)
    worst = std::max(worst, angle(t.row(i).transpose(), R * n.row(i).transpose()));
  EXPECT_LT(worst, 1e-6) << "rad";
}

TEST(JacobianNormals, HandleAndFixedPartAreClosedForm) {
  const auto P = test::cylinder_problem();
  const JacobianNormals j = jacobian_normals(*P, 1.0);
  const Eigen::Matrix3d R = P->motion.rotation_at(1.0);
  const Positions rest_n = vertex_normals(P->rest.V, P->rest.F);
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    const Region r = P->regions.labels[v];
    const Eigen::Vector3d n = rest_n.row(v), m = j.normals.row(v);
    if (r == Region::Handle || r == Region::InnerBand) EXPECT_LT(angle(m, R * n), 1e-12) << v;
    if (r == Region::OuterBand || r == Region::Fixed) EXPECT_LT(angle(m, n), 1e-12) << v;
  }
}

TEST(JacobianNormals, SupportGradientsMatchFiniteDifferencesOfTheFlow) {
  const auto P = test::cylinder_problem({.integration = R"({"method":"dopri5","tolerance":1e-10})"});
  P->integration.h_min = 1e-12;  // the tight tolerance takes small steps where the blend is steep
  P->integration.max_steps = 1000000;
  const DeformationField field = make_vfsd_field(*P, 1.0);
  const auto flow = [&](const Eigen::Vector3d& x) {
    return integrate_dopri5([&](const Eigen::Vector3d& y, double t) { return field.velocity(y, t); }, x, 0.0, 1.0,
                            P->integration);
  };
  const std::vector<int> support = P->regions.vertices(Region::Support);
  Positions pts(0, 3);
  for (std::size_t i = 0; i < support.size(); i += support.size() / 12) {
    pts.conservativeResize(pts.rows() + 1, 3);
    pts.row(pts.rows() - 1) = P->rest.V.row(support[i]);
  }
  const std::vector<Eigen::Matrix3d> F =
      deformation_gradients(*P, P->motion, pts, std::vector<Region>(pts.rows(), Region::Support));
  const double h = 1e-4;  // truncation O((h/t)²) ~ 1e-6 (t = 0.1 the tube scale), integration noise atol/h ~ 5e-6
  for (int i = 0; i < pts.rows(); ++i) {
    const Eigen::Vector3d x = pts.row(i);
    Eigen::Matrix3d Fd;
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[c] = h;
      Fd.col(c) = (flow(x + e) - flow(x - e)) / (2 * h);
    }
    EXPECT_LT((F[i] - Fd).norm() / Fd.norm(), 1e-3) << i;  // measured up to 1.5e-4, flat in h (1e-3 and 1e-4): see docs/method.md §4i
    EXPECT_NEAR(F[i].determinant(), 1.0, 1e-6) << i;  // divergence-free flow
  }
}

TEST(JacobianNormals, TransportIsTheCofactorDirection) {
  std::vector<Eigen::Matrix3d> F = {Eigen::Vector3d(2.0, 1.0, 0.5).asDiagonal(), Eigen::Matrix3d::Identity()};
  Positions n(2, 3);
  n << 1, 1, 0, 0, 0, 0;
  const Positions t = transport_normals(F, n);
  EXPECT_LT(angle(t.row(0).transpose(), Eigen::Vector3d(0.5, 1.0, 0.0)), 1e-15);
  EXPECT_EQ(t.row(1).norm(), 0.0);
  const std::vector<double> a = normal_angles(t, n);
  EXPECT_NEAR(a[0], angle(Eigen::Vector3d(0.5, 1, 0), Eigen::Vector3d(1, 1, 0)), 1e-15);
  EXPECT_EQ(a[1], 0.0);
}

}  // namespace
}  // namespace vfsd
