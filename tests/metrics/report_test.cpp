#include "metrics/report.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "deform/vfsd_deformer.h"
#include "metrics/vfsd_space_map.h"
#include "support/scenarios.h"
#include "test_shapes.h"

namespace vfsd {
namespace {

MetricsSettings fast() {
  MetricsSettings s;
  s.field.voxels_per_diagonal = 50;
  return s;
}


TEST(MetricsReport, JsonHasEveryDesignKey) {
  const Mesh box = test::test_box();
  const auto j = metrics_to_json(evaluate_metrics(box, test::apply(box.V, test::rigid), nullptr, fast()));
  for (const char* k : {"volume_rest", "volume_deformed", "volume_change_pct", "self_intersections_rest",
                        "self_intersections_deformed", "self_intersections_new", "flipped_faces",
                        "handle_rigidity_error", "fixed_max_displacement", "surface_distortion", "field_distortion"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"area_log_mean", "area_log_max", "conformal_mean", "conformal_p95", "conformal_max"})
    EXPECT_TRUE(j["surface_distortion"].contains(k)) << k;
  if (field_distortion_supported()) {
    for (const char* k : {"det_min", "det_max", "det_abs_err_mean", "isometric_mean", "conformal_p95", "voxels"})
      EXPECT_TRUE(j["field_distortion"].contains(k)) << k;
    EXPECT_EQ(j["field_distortion"]["extension"], "harmonic");
    EXPECT_NEAR(j["volume_levelset_change_pct"].get<double>(), 0.0, 0.5);
  }
  // Rigid motion: no volume change, no new intersections, no distortion.
  EXPECT_NEAR(j["volume_change_pct"].get<double>(), 0.0, 1e-10);
  EXPECT_EQ(j["self_intersections_new"], 0);
  EXPECT_EQ(j["flipped_faces"], 0);
  EXPECT_LT(j["surface_distortion"]["area_log_max"].get<double>(), 1e-12);
  // Without regions the region checks are null with a reason.
  EXPECT_TRUE(j["handle_rigidity_error"].is_null());
  EXPECT_TRUE(j.contains("regions_null_reason"));
}

TEST(MetricsReport, ScenarioRegionsAndSpaceMap) {
  test::CylinderCase c;
  c.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":60})";
  const auto problem = test::cylinder_problem(c);
  VfsdDeformer deformer;
  deformer.prepare(problem);
  const DeformResult r = deformer.deform(1.0);
  const SpaceMap phi = make_vfsd_space_map(*problem, 1.0);
  const MetricsReport rep = evaluate_metrics(problem->rest, r.positions, &problem->regions, fast(), &phi);
  const auto j = metrics_to_json(rep);
  ASSERT_FALSE(j["handle_rigidity_error"].is_null());
  EXPECT_LT(j["handle_rigidity_error"].get<double>(), 1e-12);   // H ∪ I moved in closed form
  EXPECT_EQ(j["fixed_max_displacement"].get<double>(), 0.0);    // O ∪ Fx bit-identical
  EXPECT_EQ(j["self_intersections_new"], 0);
  EXPECT_FALSE(j["surface_distortion"]["support"].is_null());
  if (field_distortion_supported()) {
    EXPECT_EQ(j["field_distortion"]["extension"], "space_map");
    EXPECT_LT(j["field_distortion"]["det_abs_err_mean"].get<double>(), 5e-3);
  }
  EXPECT_LT(std::abs(j["volume_change_pct"].get<double>()), 0.5);
  const std::string text = summarize_metrics(j);
  EXPECT_NE(text.find("intersections"), std::string::npos);
}

TEST(MetricsReport, OpenMeshGivesNullsWithReasons) {
  const Mesh box = test::test_box();
  const Mesh open{box.V, box.F.topRows(box.F.rows() - 2)};
  const auto j = metrics_to_json(evaluate_metrics(open, open.V, nullptr, fast()));
  EXPECT_TRUE(j["volume_rest"].is_null());
  EXPECT_TRUE(j["volume_change_pct"].is_null());
  EXPECT_TRUE(j["field_distortion"].is_null());
  EXPECT_NE(j["volume_null_reason"].get<std::string>().find("not closed"), std::string::npos);
  EXPECT_NE(j["field_distortion_null_reason"].get<std::string>().find("not closed"), std::string::npos);
  EXPECT_FALSE(j["self_intersections_rest"].is_null());  // still meaningful on an open mesh
}

TEST(MetricsReport, InsideOutRestGivesNullVolume) {
  Mesh box = test::test_box();
  box.F.col(1).swap(box.F.col(2));
  MetricsSettings s = fast();
  s.field_distortion = false;
  const auto j = metrics_to_json(evaluate_metrics(box, box.V, nullptr, s));
  EXPECT_TRUE(j["volume_rest"].is_null());
  EXPECT_NE(j["volume_null_reason"].get<std::string>().find("inside-out"), std::string::npos);
  EXPECT_EQ(j["field_distortion_null_reason"], "disabled");
}

TEST(MetricsReport, BadInputThrows) {
  const Mesh box = test::test_box();
  EXPECT_THROW(evaluate_metrics(box, box.V.topRows(box.V.rows() - 1), nullptr, fast()), InvalidInput);
  Positions nan = box.V;
  nan(7, 1) = std::nan("");
  try {
    evaluate_metrics(box, nan, nullptr, fast());
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 7"), std::string::npos) << e.what();
  }
  EXPECT_THROW(evaluate_metrics(Mesh{}, Positions(), nullptr, fast()), InvalidInput);
  Regions wrong;
  wrong.labels.assign(3, Region::Fixed);
  EXPECT_THROW(evaluate_metrics(box, box.V, &wrong, fast()), InvalidInput);
  MetricsSettings s = fast();
  s.intersections.max_pairs = 0;
  EXPECT_THROW(evaluate_metrics(box, box.V, nullptr, s), InvalidInput);
}

}  // namespace
}  // namespace vfsd
