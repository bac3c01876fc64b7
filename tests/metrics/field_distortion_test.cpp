#include "metrics/field_distortion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "metrics/metric_registry.h"
#include "metrics/singular_values.h"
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

// ---- Patch test of the harmonic extension: an affine map φ(X) = A·X + t is its own harmonic
// extension; the boundary values at the exact surface points, the linear ghost extrapolation and the
// three-point gradients are exact for it, and the affine part is split off before the Poisson solve,
// so det F = det A and σmax/σmin = cond(A) on every voxel (det_min and det_max bound all of them), in
// the interior and in the band, to rounding. Measured worst deviation on these shapes: 2e-14 interior,
// 5e-14 band. The old extension (values off the surface from the triangle's rotation) gave det F in
// [1.028, 1.251] for the ×1.2 stretch of the cylinder.

/// Stated bounds on |det F − det A| and |σmax/σmin − cond A| per voxel (rounding plus a wide margin).
constexpr double kInteriorTol = 1e-9;
constexpr double kBandTol = 1e-9;

struct AffineCase {
  const char* name;
  Eigen::Matrix3d A;
  Eigen::Vector3d t;
};

std::vector<AffineCase> affine_cases() {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
  shear(0, 2) = 0.3;  // x += 0.3·z: det 1, not conformal
  return {{"rigid", R, {0.3, -1.2, 2.5}},
          {"stretch_x_1.2", Eigen::Vector3d(1.2, 1.0, 1.0).asDiagonal(), Eigen::Vector3d::Zero()},
          {"anisotropic_1.2_0.9_1.1", Eigen::Vector3d(1.2, 0.9, 1.1).asDiagonal(), {0.1, 0.0, -0.2}},
          {"shear_xz_0.3", shear, Eigen::Vector3d::Zero()}};
}

void expect_region_exact(const std::optional<FieldVoxelStats>& r, const char* region, const AffineCase& c,
                         double tol) {
  SCOPED_TRACE(region);
  ASSERT_TRUE(r.has_value());
  const Eigen::Vector3d sv = singular_values(c.A);
  const double det = c.A.determinant(), cond = sv(0) / sv(2);
  const double iso = (c.A.transpose() * c.A - Eigen::Matrix3d::Identity()).norm();
  EXPECT_GT(r->voxels, 100);
  EXPECT_NEAR(r->det_min, det, tol);
  EXPECT_NEAR(r->det_max, det, tol);
  EXPECT_NEAR(r->det_abs_err_mean, std::abs(det - 1.0), tol);
  EXPECT_NEAR(r->conformal_mean, cond, tol);
  EXPECT_NEAR(r->conformal_max, cond, tol);
  EXPECT_NEAR(r->conformal_p95, cond, tol);
  EXPECT_NEAR(r->isometric_mean, iso, tol);
}

void expect_affine_exact(const Mesh& shape, const char* shape_name) {
  FieldDistortionSettings s;
  s.voxels_per_diagonal = 60;
  s.levelset_volumes = false;
  for (const AffineCase& c : affine_cases()) {
    SCOPED_TRACE(std::string(shape_name) + " " + c.name);
    const auto phi = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return c.A * x + c.t; };
    const FieldDistortion d = evaluate_field_distortion(shape, test::apply(shape.V, phi), nullptr, s);
    ASSERT_TRUE(d.available) << d.null_reason;
    EXPECT_EQ(d.extension, "harmonic");
    EXPECT_EQ(d.failed_voxels, 0);
    EXPECT_EQ(d.boundary_points_approximate, 0);
    EXPECT_GT(d.boundary_points, 0);
    // The whole set, then each region against its own bound.
    EXPECT_NEAR(d.det_min, c.A.determinant(), kBandTol);
    EXPECT_NEAR(d.det_max, c.A.determinant(), kBandTol);
    expect_region_exact(d.interior, "interior", c, kInteriorTol);
    expect_region_exact(d.band, "band", c, kBandTol);
    ASSERT_TRUE(d.interior && d.band);
    EXPECT_EQ(d.interior->voxels + d.band->voxels, d.voxels);
  }
}

TEST_F(FieldDistortionTest, HarmonicPatchTestCylinder) {
  expect_affine_exact(make_builtin_mesh("builtin:cylinder?radius=1&height=4&segments=64&rings=80"), "cylinder");
}

TEST_F(FieldDistortionTest, HarmonicPatchTestBox) { expect_affine_exact(test::test_box(), "box"); }

// Beyond affine maps: a quadratic harmonic displacement u = ε·(yz, zx, xy) is its own harmonic
// extension, and the 7-point Laplacian and the central differences are exact for quadratics, so the
// harmonic extension of its surface trace must match the space map (the same voxels, F by central
// differences, exact here) up to the boundary treatment's and the surface interpolation's errors:
// second order; measured on the cylinder at h = diag/60 (det F in [0.96, 1.0]): 8e-5 in the interior,
// 2.2e-4 in the band (the tolerances below are 2.5× that).
TEST_F(FieldDistortionTest, HarmonicQuadraticMatchesTheSpaceMap) {
  const Mesh cyl = make_cylinder({});
  const SpaceMap phi = [](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return x + 0.05 * Eigen::Vector3d(x.y() * x.z(), x.z() * x.x(), x.x() * x.y());
  };
  FieldDistortionSettings s;
  s.voxels_per_diagonal = 60;
  s.levelset_volumes = false;
  s.exterior_band = 0;  // the space map then evaluates the voxels the harmonic extension does
  const Positions W = test::apply(cyl.V, phi.map);
  const FieldDistortion harmonic = evaluate_field_distortion(cyl, W, nullptr, s);
  const FieldDistortion exact = evaluate_field_distortion(cyl, W, &phi, s);
  ASSERT_TRUE(harmonic.available && exact.available);
  ASSERT_TRUE(harmonic.interior && harmonic.band && exact.interior && exact.band);
  EXPECT_EQ(harmonic.interior->voxels, exact.interior->voxels);
  EXPECT_GT(exact.interior->det_max - exact.interior->det_min, 0.03) << "the map is not trivial";
  const auto compare = [](const FieldVoxelStats& a, const FieldVoxelStats& b, double tol) {
    EXPECT_NEAR(a.det_min, b.det_min, tol);
    EXPECT_NEAR(a.det_max, b.det_max, tol);
    EXPECT_NEAR(a.det_abs_err_mean, b.det_abs_err_mean, tol);
    EXPECT_NEAR(a.conformal_mean, b.conformal_mean, tol);
    EXPECT_NEAR(a.conformal_max, b.conformal_max, tol);
    EXPECT_NEAR(a.isometric_mean, b.isometric_mean, tol);
  };
  std::cout << "quadratic: interior det [" << harmonic.interior->det_min << ", " << harmonic.interior->det_max
            << "] vs [" << exact.interior->det_min << ", " << exact.interior->det_max << "]; band det ["
            << harmonic.band->det_min << ", " << harmonic.band->det_max << "] vs [" << exact.band->det_min << ", "
            << exact.band->det_max << "]; conformal max " << harmonic.band->conformal_max << " vs "
            << exact.band->conformal_max << "\n";
  {
    SCOPED_TRACE("interior");
    compare(*harmonic.interior, *exact.interior, 2e-4);
  }
  {
    SCOPED_TRACE("band");
    compare(*harmonic.band, *exact.band, 5e-4);
  }
}

// The reproduction: ×1.2 along x on the 64×80 cylinder at the default voxel size gave det F
// in [1.028, 1.251], mean |det F − 1| 0.191 (true: 1.2, 1.2, 0.2).
TEST_F(FieldDistortionTest, StretchHarmonicCylinderAtDefaultVoxelSize) {
  const Mesh cyl = make_cylinder({});
  FieldDistortionSettings s;
  s.levelset_volumes = false;
  const FieldDistortion d = evaluate_field_distortion(cyl, test::apply(cyl.V, test::stretch_x), nullptr, s);
  ASSERT_TRUE(d.available) << d.null_reason;
  EXPECT_NEAR(d.det_min, 1.2, kBandTol);
  EXPECT_NEAR(d.det_max, 1.2, kBandTol);
  EXPECT_NEAR(d.det_abs_err_mean, 0.2, kBandTol);
  EXPECT_NEAR(d.conformal_mean, 1.2, kBandTol);
  EXPECT_NEAR(d.conformal_p95, 1.2, kBandTol);
}

// A voxel centre exactly on the surface (box faces on the grid): the boundary point sits at the
// floor min_boundary_fraction, and the result stays exact for an affine map.
TEST_F(FieldDistortionTest, HarmonicSurfaceThroughVoxelCentres) {
  const Mesh box = make_box({.size_x = 1.0, .size_y = 1.0, .size_z = 2.0, .nx = 4, .ny = 4, .nz = 8});
  FieldDistortionSettings s;
  s.voxel_size = 0.1;
  s.levelset_volumes = false;
  const auto phi = [](const Eigen::Vector3d& x) -> Eigen::Vector3d { return {1.2 * x.x(), 0.9 * x.y(), x.z()}; };
  const FieldDistortion d = evaluate_field_distortion(box, test::apply(box.V, phi), nullptr, s);
  ASSERT_TRUE(d.available) << d.null_reason;
  EXPECT_NEAR(d.det_min, 1.08, kBandTol);
  EXPECT_NEAR(d.det_max, 1.08, kBandTol);
  EXPECT_NEAR(d.conformal_p95, 1.2 / 0.9, kBandTol);
}

// A slab thinner than two voxels has no voxel farther than h inside: the interior statistics are
// null with a reason in the report, the band ones are there, and the whole-set keys are unchanged.
TEST_F(FieldDistortionTest, ThinShapeHasANullInteriorAndABand) {
  const Mesh slab = make_box({.size_x = 2.0, .size_y = 2.0, .size_z = 0.1, .nx = 8, .ny = 8, .nz = 1});
  MetricOptions o;
  o.field.voxel_size = 0.06;  // half thickness 0.05 < h
  const Positions stretched = test::apply(slab.V, test::stretch_x);
  MetricInput in;
  in.rest = &slab;
  in.deformed = &stretched;
  const auto j = compute_metrics({"field_distortion"}, in, o);
  const auto& f = j["field_distortion"];
  ASSERT_FALSE(f.is_null()) << j.dump();
  EXPECT_TRUE(f["interior"].is_null());
  EXPECT_TRUE(f.contains("interior_null_reason"));
  ASSERT_TRUE(f["band"].is_object());
  for (const char* k : {"voxels", "det_min", "det_max", "det_abs_err_mean", "det_nonpositive_fraction",
                        "isometric_mean", "conformal_mean", "conformal_p95", "conformal_max"})
    EXPECT_TRUE(f["band"].contains(k)) << k;
  EXPECT_EQ(f["band"]["voxels"], f["voxels"]);
  EXPECT_NEAR(f["band"]["det_min"].get<double>(), 1.2, kBandTol);
  EXPECT_NEAR(f["det_max"].get<double>(), 1.2, kBandTol);
  EXPECT_GT(f["boundary_points"].get<long long>(), 0);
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
  // practice (this test and docs/baselines.md §2(c)) the error is 1–2 orders below that.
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
