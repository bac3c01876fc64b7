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

TEST(VfsdSpaceMap, AgreesWithTheDeformerOnSupportVertices) {
  const auto problem = test::cylinder_problem(bend60());
  VfsdDeformer deformer;
  deformer.prepare(problem);
  const DeformResult r = deformer.deform(1.0);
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

TEST(VfsdSpaceMap, BentCylinderPreservesVolumeInTheInterior) {
  if (!field_distortion_supported()) GTEST_SKIP() << "built without OpenVDB";
  const auto problem = test::cylinder_problem(bend60());
  VfsdDeformer deformer;
  deformer.prepare(problem);
  const DeformResult r = deformer.deform(1.0);
  const SpaceMap phi = make_vfsd_space_map(*problem, 1.0);
  FieldDistortionSettings s;
  s.voxels_per_diagonal = 60;  // h ≈ 0.08
  s.exterior_band = 0;         // interior only
  s.levelset_volumes = false;
  const FieldDistortion d = evaluate_field_distortion(problem->rest, r.positions, &phi, s);
  ASSERT_TRUE(d.available) << d.null_reason;
  EXPECT_EQ(d.failed_voxels, 0);
  // The field is divergence-free, so det F = 1 exactly; what remains is the integration error
  // differenced over 2h plus the O(h²) central-difference error of a strongly bent map.
  EXPECT_LT(d.det_abs_err_mean, 2e-3) << "det min " << d.det_min << " max " << d.det_max;
  std::cout << "bent cylinder h " << d.voxel_size << ": " << d.voxels << " voxels, mean |det F - 1| "
            << d.det_abs_err_mean << ", det F in [" << d.det_min << ", " << d.det_max << "]\n";
  EXPECT_GT(d.det_min, 0.8);
  EXPECT_LT(d.det_max, 1.2);
  EXPECT_GT(d.conformal_p95, 1.0);
}

}  // namespace
}  // namespace vfsd
