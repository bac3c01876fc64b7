#include "metrics/vfsd_space_map.h"

#include <gtest/gtest.h>

#include <iostream>

#include "deform/vfsd_deformer.h"
#include "metrics/field_distortion.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

test::CylinderCase bend60() {
  test::CylinderCase c;  // builtin:cylinder?segments=32&rings=40, octagons at z = 0.6 / 3.4, t = 0.1
  c.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":60})";
  c.integration = R"({"method":"dopri5","tolerance":1e-8})";
  return c;
}

/// The bend60() problem and its VFSD deformation at λ = 1.
struct BentCylinder {
  std::shared_ptr<const Problem> problem;
  DeformResult result;
};
BentCylinder bent_cylinder() {
  BentCylinder b{test::cylinder_problem(bend60()), {}};
  // Double-precision kernel: the map evaluates the scalar field, so the two agree to rounding (the default
  // single-precision kernel agrees to the integration tolerance, see lane_driver_test).
  VfsdDeformer deformer({.kernel = KernelPath::Double});
  deformer.prepare(b.problem);
  b.result = deformer.deform(1.0);
  return b;
}

TEST(VfsdSpaceMap, AgreesWithTheDeformerOnSupportVertices) {
  const auto [problem, r] = bent_cylinder();
  const SpaceMap phi = make_vfsd_space_map(*problem, 1.0);
  double worst = 0.0;
  for (int v : problem->regions.vertices(Region::Support))
    worst = std::max(worst, (phi(problem->rest.V.row(v).transpose()) - r.positions.row(v).transpose()).norm());
  EXPECT_LT(worst, 1e-12);
  // Inner-band vertices lie in the inner tube, where b = 1: the flow is the rigid motion there (far
  // from the tube, on H, the flow and the closed-form T differ: b < 1; the deformer uses T on H).
  const double atol = problem->integration.atol;
  for (int v : problem->regions.vertices(Region::InnerBand))
    EXPECT_LT((phi(problem->rest.V.row(v).transpose()) - r.positions.row(v).transpose()).norm(), 100 * atol) << v;
}

TEST(VfsdSpaceMap, IdentityForZeroAmount) {
  const auto problem = test::cylinder_problem(bend60());
  const SpaceMap phi = make_vfsd_space_map(*problem, 0.0);
  EXPECT_EQ(phi(Eigen::Vector3d(0.1, 0.2, 2.0)), Eigen::Vector3d(0.1, 0.2, 2.0));
  EXPECT_THROW(make_vfsd_space_map(*problem, std::nan("")), InvalidInput);
}

// The variational Jacobian is the derivative of the map: central differences of φ (step 1e-4, error
// O(1e-8) for this smooth field plus the integration error 1e-8·L / 1e-4) agree within 1e-3.
TEST(VfsdSpaceMap, JacobianMatchesDifferencesOfTheMap) {
  const auto problem = test::cylinder_problem(bend60());
  const SpaceMap phi = make_vfsd_space_map(*problem, 1.0);
  ASSERT_TRUE(phi.with_jacobian);
  const double eps = 1e-4;
  for (const Eigen::Vector3d& X : {Eigen::Vector3d(0.2, -0.1, 2.2), Eigen::Vector3d(-0.3, 0.25, 2.0),
                                   Eigen::Vector3d(0.0, 0.4, 2.8), Eigen::Vector3d(0.35, 0.1, 2.5)}) {
    Eigen::Matrix3d F;
    const Eigen::Vector3d Y = phi.with_jacobian(X, F);
    EXPECT_LT((Y - phi(X)).norm(), 10 * problem->integration.atol) << X.transpose();
    Eigen::Matrix3d G;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = eps * Eigen::Vector3d::Unit(k);
      G.col(k) = (phi(X + e) - phi(X - e)) / (2 * eps);
    }
    EXPECT_LT((F - G).norm(), 1e-3) << X.transpose() << "\nF\n" << F << "\nG\n" << G;
    EXPECT_GT((F - Eigen::Matrix3d::Identity()).norm(), 0.05) << "the map is not trivial at " << X.transpose();
  }
}

FieldDistortion bent_cylinder_field(const SpaceMap& phi, int exterior_band, const Problem& problem,
                                    const Positions& deformed, double voxels_per_diagonal = 60) {
  FieldDistortionSettings s;
  s.voxels_per_diagonal = voxels_per_diagonal;  // 60: h ≈ 0.08
  s.exterior_band = exterior_band;
  s.levelset_volumes = false;
  return evaluate_field_distortion(problem.rest, deformed, &phi, s);
}

// The issue's property: the field is divergence-free, so det F = 1 up to the integration tolerance
// (1e-8 of the diagonal) everywhere the flow is smooth, handle side and exterior band included.
TEST(VfsdSpaceMap, BentCylinderKeepsDetFAtTheIntegrationTolerance) {
  if (!field_distortion_supported()) GTEST_SKIP() << "built without OpenVDB";
  const auto [problem, r] = bent_cylinder();
  const SpaceMap phi = make_vfsd_space_map(*problem, 1.0);
  // h ≈ 0.11, interior and a one-voxel exterior band: ~1e4 path lines with their variational
  // matrices (about 1 s; minutes under the sanitizers).
  const FieldDistortion d = bent_cylinder_field(phi, 1, *problem, r.positions, 45);
  ASSERT_TRUE(d.available) << d.null_reason;
  EXPECT_EQ(d.gradient, "variational");
  EXPECT_EQ(d.failed_voxels, 0);
  std::cout << "bent cylinder (variational) h " << d.voxel_size << ": " << d.voxels << " voxels, mean |det F - 1| "
            << d.det_abs_err_mean << ", det F in [" << d.det_min << ", " << d.det_max << "], conformal p95 "
            << d.conformal_p95 << "\n";
  EXPECT_LT(d.det_abs_err_mean, 1e-6);
  EXPECT_GT(d.det_min, 1.0 - 1e-4);
  EXPECT_LT(d.det_max, 1.0 + 1e-4);
  EXPECT_GT(d.conformal_p95, 1.01);  // a 60° bend is far from isometric there
  EXPECT_EQ(d.det_nonpositive_fraction, 0.0);
}

// Central differences of the same map (no Jacobian given): det F = 1 up to the O(h²) differencing
// error of a strongly bent map, about 1e-3 at h = 0.08.
TEST(VfsdSpaceMap, CentralDifferencesOfTheFlowApproachOne) {
  if (!field_distortion_supported()) GTEST_SKIP() << "built without OpenVDB";
  const auto [problem, r] = bent_cylinder();
  const SpaceMap phi(make_vfsd_space_map(*problem, 1.0).map);
  ASSERT_FALSE(phi.with_jacobian);
  const FieldDistortion d = bent_cylinder_field(phi, 0, *problem, r.positions);
  ASSERT_TRUE(d.available) << d.null_reason;
  EXPECT_EQ(d.gradient, "central_differences");
  EXPECT_EQ(d.failed_voxels, 0);
  std::cout << "bent cylinder (central differences) h " << d.voxel_size << ": mean |det F - 1| "
            << d.det_abs_err_mean << ", det F in [" << d.det_min << ", " << d.det_max << "]\n";
  EXPECT_LT(d.det_abs_err_mean, 2e-3);
  EXPECT_GT(d.det_min, 0.8);
  EXPECT_LT(d.det_max, 1.2);
}

}  // namespace
}  // namespace vfsd
