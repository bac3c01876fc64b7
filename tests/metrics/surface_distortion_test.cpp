#include "metrics/surface_distortion.h"

#include <gtest/gtest.h>

#include "test_shapes.h"

namespace vfsd {
namespace {

TEST(SurfaceDistortion, RigidMotionIsUndistorted) {
  const Mesh s = test::make_icosphere(3);
  const SurfaceDistortion d = evaluate_surface_distortion(s, test::apply(s.V, test::rigid));
  EXPECT_LT(d.all.area_log_max, 1e-12);
  EXPECT_NEAR(d.all.conformal_max, 1.0, 1e-7);
  EXPECT_EQ(d.flipped_faces, 0);
  EXPECT_EQ(d.collapsed_faces, 0);
}

TEST(SurfaceDistortion, LargeRotationFlipsNothing) {
  // Rotating by 2 rad turns many normals by more than 90° against rest, yet nothing folds over.
  const Mesh s = test::make_icosphere(3);
  const SurfaceDistortion d = evaluate_surface_distortion(s, test::apply(s.V, test::rigid));
  EXPECT_GT(d.flipped_faces_vs_rest, 0);
  EXPECT_EQ(d.flipped_faces, 0);
}

TEST(SurfaceDistortion, StretchOnMatchingFaces) {
  // ×1.2 along x: faces with normal ±x keep area (ratio 1, conformal 1); faces with normal ±y or ±z
  // get area ratio 1.2 and conformal ratio 1.2. Uniform ×1.2: area ratio 1.44 everywhere, conformal 1.
  const Mesh box = test::test_box();
  const Positions Wx = test::apply(box.V, test::stretch_x), Wu = test::apply(box.V, test::stretch_uniform);
  for (int f = 0; f < box.num_faces(); ++f) {
    const Eigen::Vector3d a = box.V.row(box.F(f, 0)), b = box.V.row(box.F(f, 1)), c = box.V.row(box.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector2d sx = triangle_singular_values(a, b, c, Wx.row(box.F(f, 0)), Wx.row(box.F(f, 1)), Wx.row(box.F(f, 2)));
    const Eigen::Vector2d su = triangle_singular_values(a, b, c, Wu.row(box.F(f, 0)), Wu.row(box.F(f, 1)), Wu.row(box.F(f, 2)));
    EXPECT_NEAR(su(0) * su(1), 1.44, 1e-12);
    EXPECT_NEAR(su(0) / su(1), 1.0, 1e-7);
    const double expect = std::abs(n.x()) > 0.5 ? 1.0 : 1.2;
    EXPECT_NEAR(sx(0) * sx(1), expect, 1e-12) << f;
    EXPECT_NEAR(sx(0) / sx(1), expect, 1e-12) << f;
  }
  const SurfaceDistortion d = evaluate_surface_distortion(box, Wu);
  EXPECT_NEAR(d.all.area_log_mean, std::log(1.44), 1e-12);
  EXPECT_NEAR(d.all.conformal_p95, 1.0, 1e-7);
}

TEST(SurfaceDistortion, TwistIsNotConformal) {
  const Mesh c = make_cylinder({.segments = 32, .rings = 40});
  const SurfaceDistortion d = evaluate_surface_distortion(c, test::apply(c.V, test::twist));
  EXPECT_GT(d.all.conformal_p95, 1.1);
  EXPECT_EQ(d.flipped_faces, 0);
}

TEST(SurfaceDistortion, InPlaneFoldIsFlipped) {
  // Slide one vertex of the box's top grid (z = 4) across two neighbours in +x: the faces on its
  // right fold over (their normals point down) while no face intersects another in 3D space.
  const Mesh box = test::test_box();
  int v = -1;
  for (int i = 0; i < box.num_vertices(); ++i)
    if (std::abs(box.V(i, 2) - 4.0) < 1e-12 && std::abs(box.V(i, 0) - 0.5) < 1e-12 && std::abs(box.V(i, 1) - 0.5) < 1e-12)
      v = i;
  ASSERT_GE(v, 0);
  Positions W = box.V;
  W(v, 0) += 0.2;  // grid spacing 0.125
  const SurfaceDistortion d = evaluate_surface_distortion(box, W);
  EXPECT_GT(d.flipped_faces, 0);
  EXPECT_EQ(d.flipped_faces, d.flipped_faces_vs_rest);
}

TEST(SurfaceDistortion, SupportStatisticsUseTheFlags) {
  const Mesh box = test::test_box();
  std::vector<unsigned char> flags(box.num_faces(), 0);
  flags[0] = flags[1] = 1;
  const SurfaceDistortion d = evaluate_surface_distortion(box, test::apply(box.V, test::stretch_uniform), &flags);
  EXPECT_EQ(d.support.faces, 2);
  EXPECT_EQ(d.all.faces, box.num_faces());
}

}  // namespace
}  // namespace vfsd
