// Issue 20: refine_to_size reaches the vertex count exactly without changing the shape.
#include "datasets_gen/refine_to_size.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "mesh/builtin.h"

namespace vfsd::datasets {
namespace {

TEST(RefineToSize, ReachesTheTargetWithinTheToleranceAndKeepsTheShape) {
  const Mesh m = make_builtin_mesh("builtin:capsule?radius=0.5&length=3&segments=32");
  const int target = 7 * m.num_vertices() + 13;
  const RefinedToSize r = refine_to_size(m, target);
  EXPECT_EQ(r.mesh.num_vertices(), target);
  EXPECT_EQ(r.added_vertices, target - m.num_vertices());
  EXPECT_LT(r.longest_edge_after, r.longest_edge_before);
  // Old vertices keep their indices and positions.
  ASSERT_GE(r.mesh.num_vertices(), m.num_vertices());
  EXPECT_TRUE((r.mesh.V.topRows(m.num_vertices()).array() == m.V.array()).all());
  // Every new vertex lies on an old face (midpoints of old edges, recursively): its distance to the
  // closest old face is rounding. Checked against the capsule's exact surface would need the
  // analytic shape; the faces' planes suffice: each new vertex lies in the plane of some old face
  // within 1e-12, and inside the old bounding box.
  const Eigen::Vector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  for (int v = m.num_vertices(); v < r.mesh.num_vertices(); v += 37) {
    const Eigen::Vector3d x = r.mesh.V.row(v).transpose();
    EXPECT_TRUE(((x - lo).array() >= -1e-12).all() && ((hi - x).array() >= -1e-12).all()) << v;
    double best = 1e300;
    for (int f = 0; f < m.num_faces(); ++f) {
      const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() == 0) continue;
      // In the face's plane and within its (slightly inflated) bounding box.
      const Eigen::Vector3d flo = a.cwiseMin(b).cwiseMin(c), fhi = a.cwiseMax(b).cwiseMax(c);
      if (((x - flo).array() < -1e-9).any() || ((fhi - x).array() < -1e-9).any()) continue;
      best = std::min(best, std::abs(n.normalized().dot(x - a)));
    }
    EXPECT_LT(best, 1e-12) << "vertex " << v << " is off the old surface";
  }
  // Surface area is unchanged (the same point set).
  const auto area = [](const Mesh& q) {
    double s = 0;
    for (int f = 0; f < q.num_faces(); ++f)
      s += 0.5 * (q.V.row(q.F(f, 1)) - q.V.row(q.F(f, 0))).cross(q.V.row(q.F(f, 2)) - q.V.row(q.F(f, 0))).norm();
    return s;
  };
  EXPECT_NEAR(area(r.mesh), area(m), 1e-9 * area(m));
}

TEST(RefineToSize, LargeEnoughMeshIsReturnedAsIs) {
  const Mesh m = make_builtin_mesh("builtin:capsule?radius=0.5&length=3&segments=32");
  const RefinedToSize r = refine_to_size(m, m.num_vertices() - 1);
  EXPECT_EQ(r.mesh.num_vertices(), m.num_vertices());
  EXPECT_EQ(r.added_vertices, 0);
}

TEST(RefineToSize, BadSettingsAreInvalidInput) {
  const Mesh m = make_builtin_mesh("builtin:capsule?radius=0.5&length=3&segments=16");
  EXPECT_THROW(refine_to_size(m, 0), InvalidInput);
}

}  // namespace
}  // namespace vfsd::datasets
