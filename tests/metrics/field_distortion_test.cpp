#include "metrics/field_distortion.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/errors.h"
#include "test_shapes.h"

namespace vfsd {
namespace {

class FieldDistortionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!field_distortion_supported()) GTEST_SKIP() << "built without OpenVDB";
  }
  static FieldDistortionSettings coarse() {
    FieldDistortionSettings s;
    s.voxels_per_diagonal = 60;
    return s;
  }
};

TEST_F(FieldDistortionTest, RigidSpaceMapHasUnitDeterminant) {
  const Mesh box = test::test_box();
  const SpaceMap phi = test::rigid;
  const FieldDistortion d = evaluate_field_distortion(box, test::apply(box.V, test::rigid), &phi, coarse());
  ASSERT_TRUE(d.available) << d.null_reason;
  EXPECT_EQ(d.extension, "space_map");
  EXPECT_GT(d.voxels, 1000);
  EXPECT_NEAR(d.det_min, 1.0, 1e-9);
  EXPECT_NEAR(d.det_max, 1.0, 1e-9);
  EXPECT_LT(d.isometric_mean, 1e-9);
  EXPECT_NEAR(d.conformal_p95, 1.0, 1e-7);
  EXPECT_EQ(d.det_nonpositive_fraction, 0.0);
}

TEST_F(FieldDistortionTest, RigidHarmonicExtensionIsExact) {
  // The Dirichlet values are exact for rigid maps and the harmonic extension of an affine map is
  // itself: det F = 1 up to the Poisson tolerance.
  const Mesh s = test::make_icosphere(3);
  const FieldDistortion d = evaluate_field_distortion(s, test::apply(s.V, test::rigid), nullptr, coarse());
  ASSERT_TRUE(d.available) << d.null_reason;
  EXPECT_EQ(d.extension, "harmonic");
  EXPECT_NEAR(d.det_min, 1.0, 1e-5);
  EXPECT_NEAR(d.det_max, 1.0, 1e-5);
  EXPECT_LT(d.isometric_mean, 1e-5);
}

TEST_F(FieldDistortionTest, StretchSpaceMapHasDeterminant1_2) {
  const Mesh box = test::test_box();
  const SpaceMap phi = test::stretch_x;
  const FieldDistortion d = evaluate_field_distortion(box, test::apply(box.V, test::stretch_x), &phi, coarse());
  ASSERT_TRUE(d.available);
  EXPECT_NEAR(d.det_min, 1.2, 1e-9);
  EXPECT_NEAR(d.det_max, 1.2, 1e-9);
  EXPECT_NEAR(d.conformal_p95, 1.2, 1e-9);
  EXPECT_NEAR(d.det_abs_err_mean, 0.2, 1e-9);
  // ‖FᵀF − I‖_F = 1.44 − 1.
  EXPECT_NEAR(d.isometric_mean, 0.44, 1e-9);
}

TEST_F(FieldDistortionTest, StretchHarmonicIsCloseToTheTruth) {
  const Mesh box = test::test_box();
  const FieldDistortion d = evaluate_field_distortion(box, test::apply(box.V, test::stretch_x), nullptr, coarse());
  ASSERT_TRUE(d.available);
  // The Dirichlet values are exact only for rigid motions: near the surface the non-rigid part of the
  // map is carried into the band with its tangential gradient only, so det F is underestimated
  // there (measured mean |det F − 1| = 0.169 against the true 0.2 at h = diag/60).
  EXPECT_NEAR(d.det_abs_err_mean, 0.2, 0.05);
  EXPECT_NEAR(d.conformal_p95, 1.2, 0.1);
}

TEST_F(FieldDistortionTest, TwistKeepsVolumeButIsNotConformal) {
  const Mesh box = test::test_box();
  const SpaceMap phi = test::twist;
  const FieldDistortion d = evaluate_field_distortion(box, test::apply(box.V, test::twist), &phi, coarse());
  ASSERT_TRUE(d.available);
  // Central differences of a map with det ≡ 1: error O(h²·|φ'''|) (h = 0.07 here).
  EXPECT_LT(d.det_abs_err_mean, 1e-3);
  EXPECT_GT(d.conformal_p95, 1.1);
  EXPECT_GT(d.isometric_mean, 0.05);
}

TEST_F(FieldDistortionTest, LevelSetVolumeMatchesMeshVolume) {
  // Stated bound: |V_levelset − V_mesh| ≤ 0.5·h·A (A the surface area, h the voxel size); in
  // practice (this test and BASELINES.md §2c) the error is 1–2 orders below that.
  for (const Mesh& m : {test::make_icosphere(4), test::test_box(), make_cylinder({})}) {
    const double h = bounding_box_diagonal(m.V) / 100.0;
    double area = 0.0;
    for (int f = 0; f < m.num_faces(); ++f)
      area += 0.5 * (m.V.row(m.F(f, 1)) - m.V.row(m.F(f, 0))).cross(m.V.row(m.F(f, 2)) - m.V.row(m.F(f, 0))).norm();
    const auto v = levelset_volume(m.V, m.F, h);
    ASSERT_TRUE(v.has_value());
    const double exact = signed_volume(m.V, m.F);
    EXPECT_LE(std::abs(*v - exact), 0.5 * h * area) << "relative " << (*v - exact) / exact;
    EXPECT_LE(std::abs(*v - exact) / exact, 0.01);
  }
}

TEST_F(FieldDistortionTest, WritesVdbFiles) {
  const Mesh box = test::test_box();
  const auto dir = std::filesystem::temp_directory_path() / ("vfsd_metrics_vdb_" + std::to_string(::getpid()));
  FieldDistortionSettings s = coarse();
  s.vdb_dir = dir;
  const FieldDistortion d = evaluate_field_distortion(box, box.V, nullptr, s);
  ASSERT_EQ(d.vdb_files.size(), 3u);
  for (const auto& p : d.vdb_files) EXPECT_GT(std::filesystem::file_size(p), 100u) << p;
  std::filesystem::remove_all(dir);
}

TEST_F(FieldDistortionTest, FailingSpaceMapVoxelsAreCounted) {
  const Mesh box = test::test_box();
  const SpaceMap phi = [](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    if (x.z() > 3.5) throw SolverFailure("no");
    return x;
  };
  const FieldDistortion d = evaluate_field_distortion(box, box.V, &phi, coarse());
  ASSERT_TRUE(d.available);
  EXPECT_GT(d.failed_voxels, 0);
  EXPECT_NEAR(d.det_max, 1.0, 1e-12);
}

TEST_F(FieldDistortionTest, TooManyVoxelsIsNullWithReason) {
  const Mesh box = test::test_box();
  FieldDistortionSettings s;
  s.voxel_size = 1e-4;
  const FieldDistortion d = evaluate_field_distortion(box, box.V, nullptr, s);
  EXPECT_FALSE(d.available);
  EXPECT_NE(d.null_reason.find("max_voxels"), std::string::npos);
}

TEST_F(FieldDistortionTest, BadSettingsThrow) {
  const Mesh box = test::test_box();
  FieldDistortionSettings s;
  s.voxel_size = -1;
  EXPECT_THROW(evaluate_field_distortion(box, box.V, nullptr, s), InvalidInput);
  s = {};
  s.exterior_band = 5;
  EXPECT_THROW(evaluate_field_distortion(box, box.V, nullptr, s), InvalidInput);
  EXPECT_THROW(evaluate_field_distortion(box, box.V.topRows(2), nullptr, {}), InvalidInput);
}

}  // namespace
}  // namespace vfsd
