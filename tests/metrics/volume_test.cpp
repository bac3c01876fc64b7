#include "metrics/volume.h"

#include <gtest/gtest.h>

#include "test_shapes.h"

namespace vfsd {
namespace {

TEST(Volume, BoxIsExact) {
  const Mesh box = test::test_box();
  const VolumeMetrics v = evaluate_volume(box, box.V);
  ASSERT_TRUE(v.rest.has_value()) << v.null_reason;
  EXPECT_NEAR(*v.rest, 4.0, 1e-12);
  EXPECT_NEAR(*v.change_pct, 0.0, 1e-12);
}

TEST(Volume, CylinderEqualsInscribedPrism) {
  // A capped cylinder with n segments is exactly a prism over the inscribed n-gon: V = n/2·R²·sin(2π/n)·H.
  for (int n : {8, 32, 64}) {
    const Mesh c = make_cylinder({.radius = 1.0, .height = 4.0, .segments = n, .rings = 10});
    const VolumeMetrics v = evaluate_volume(c, c.V);
    ASSERT_TRUE(v.rest.has_value()) << v.null_reason;
    EXPECT_NEAR(*v.rest, 0.5 * n * std::sin(2 * M_PI / n) * 4.0, 1e-11) << n;
  }
}

TEST(Volume, SphereWithinTessellationBound) {
  // Inscribed polyhedron: every face plane is at distance d >= sqrt(1 - rho²) from the centre, rho
  // the face circumradius <= e/sqrt(3) (e the longest edge), so 0 < 4π/3 − V <= 4π·rho² <= 4π e²/3.
  for (int levels : {2, 3, 4}) {
    const Mesh s = test::make_icosphere(levels);
    double e = 0.0;
    for (int f = 0; f < s.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) e = std::max(e, (s.V.row(s.F(f, k)) - s.V.row(s.F(f, (k + 1) % 3))).norm());
    const VolumeMetrics v = evaluate_volume(s, s.V);
    ASSERT_TRUE(v.rest.has_value()) << v.null_reason;
    const double deficit = 4.0 * M_PI / 3.0 - *v.rest;
    EXPECT_GT(deficit, 0.0);
    EXPECT_LE(deficit, 4.0 * M_PI * e * e / 3.0) << "levels " << levels;
    EXPECT_NEAR(*v.rest, signed_volume(s.V, s.F), 1e-12);
  }
}

TEST(Volume, RigidMotionKeepsVolume) {
  const Mesh s = test::make_icosphere(3);
  const VolumeMetrics v = evaluate_volume(s, test::apply(s.V, test::rigid));
  ASSERT_TRUE(v.change_pct.has_value());
  EXPECT_NEAR(*v.change_pct, 0.0, 1e-10);
}

TEST(Volume, UniformStretchScalesVolume) {
  const Mesh box = test::test_box();
  const VolumeMetrics v = evaluate_volume(box, test::apply(box.V, test::stretch_uniform));
  EXPECT_NEAR(*v.deformed, 4.0 * 1.728, 1e-11);
}

TEST(Volume, OpenMeshGetsNullWithReason) {
  Mesh box = test::test_box();
  Mesh open{box.V, box.F.topRows(box.F.rows() - 1)};
  const VolumeMetrics v = evaluate_volume(open, open.V);
  EXPECT_FALSE(v.rest.has_value());
  EXPECT_FALSE(v.change_pct.has_value());
  EXPECT_NE(v.null_reason.find("not closed"), std::string::npos) << v.null_reason;
}

TEST(Volume, InsideOutMeshGetsNullWithReason) {
  Mesh box = test::test_box();
  box.F.col(1).swap(box.F.col(2));
  const VolumeMetrics v = evaluate_volume(box, box.V);
  EXPECT_FALSE(v.rest.has_value());
  EXPECT_NE(v.null_reason.find("inside-out"), std::string::npos) << v.null_reason;
}

TEST(Volume, InconsistentOrientationGetsNullWithReason) {
  Mesh box = test::test_box();
  std::swap(box.F(0, 1), box.F(0, 2));  // one face flipped
  const VolumeMetrics v = evaluate_volume(box, box.V);
  EXPECT_FALSE(v.rest.has_value());
  EXPECT_FALSE(v.null_reason.empty());
}

TEST(Volume, SizeMismatchThrows) {
  const Mesh box = test::test_box();
  EXPECT_THROW(evaluate_volume(box, box.V.topRows(3)), InvalidInput);
}

}  // namespace
}  // namespace vfsd
