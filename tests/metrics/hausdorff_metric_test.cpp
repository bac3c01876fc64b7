#include "metrics/hausdorff_metric.h"

#include <gtest/gtest.h>

#include "mesh/validate.h"
#include "metrics/metric_registry.h"
#include "support/scenarios.h"
#include "test_shapes.h"

namespace vfsd {
namespace {

TEST(HausdorffMetric, ZeroForTheRestMesh) {
  const Mesh box = test::test_box();
  const HausdorffDistance h = vertex_hausdorff(box, box.V, {});
  EXPECT_EQ(h.max(), 0.0);
  EXPECT_EQ(h.faces, box.num_faces());
}

// A box translated by t along x: the vertices of the moved ±x faces lie exactly t from the rest
// surface (they are the farthest sampled points), every other vertex closer.
TEST(HausdorffMetric, TranslatedBoxIsTheOffset) {
  const Mesh box = test::test_box();
  const double t = 0.05;
  Positions moved = box.V;
  moved.col(0).array() += t;
  const HausdorffDistance h = vertex_hausdorff(box, moved, {});
  EXPECT_NEAR(h.deformed_to_rest, t, 1e-12);
  EXPECT_NEAR(h.rest_to_deformed, t, 1e-12);
}

// Only the selected faces count: moving vertices of unselected faces changes nothing.
TEST(HausdorffMetric, OnlySelectedFacesCount) {
  const Mesh box = test::test_box();
  std::vector<unsigned char> selected(static_cast<std::size_t>(box.num_faces()), 0);
  selected[0] = 1;
  Positions moved = box.V;
  std::vector<unsigned char> in_face0(static_cast<std::size_t>(box.num_vertices()), 0);
  for (int k = 0; k < 3; ++k) in_face0[box.F(0, k)] = 1;
  for (int v = 0; v < box.num_vertices(); ++v)
    if (!in_face0[v]) moved.row(v) *= 2.0;
  EXPECT_EQ(vertex_hausdorff(box, moved, selected).max(), 0.0);
}

// Through the registry on a VFSD-style problem: the fixed side stays (0) but the handle side moves
// rigidly away from where it was, so the figure is the handle's displacement, not 0.
TEST(HausdorffMetric, RegistryEntryExcludesTheSupport) {
  const auto problem = test::cylinder_problem();
  Positions moved = problem->rest.V;
  for (int v = 0; v < moved.rows(); ++v)
    if (problem->regions.labels[v] == Region::Support) moved(v, 0) += 0.3;  // only the support moves
  MetricInput in;
  in.rest = &problem->rest;
  in.deformed = &moved;
  in.regions = &problem->regions;
  const auto j = compute_metrics({"hausdorff"}, in);
  ASSERT_TRUE(j["hausdorff_outside_support"].is_object()) << j.dump();
  EXPECT_EQ(j["hausdorff_outside_support"]["max_relative"].get<double>(), 0.0);
  EXPECT_FALSE(j["hausdorff_outside_support"]["whole_mesh"].get<bool>());
  in.regions = nullptr;  // the whole mesh: now the moved support counts
  const auto all = compute_metrics({"hausdorff"}, in);
  EXPECT_GT(all["hausdorff_outside_support"]["max_relative"].get<double>(), 0.0);
  EXPECT_LE(all["hausdorff_outside_support"]["max_relative"].get<double>(),
            0.3 / bounding_box_diagonal(problem->rest.V) + 1e-12);
}

}  // namespace
}  // namespace vfsd
