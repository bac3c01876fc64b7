#include "metrics/metric_registry.h"

#include <gtest/gtest.h>

#include <set>

#include "core/errors.h"
#include "core/json_path.h"
#include "deform/vfsd_deformer.h"
#include "support/scenarios.h"
#include "test_shapes.h"

namespace vfsd {
namespace {

MetricOptions fast() {
  MetricOptions o;
  o.field.voxels_per_diagonal = 50;
  return o;
}

MetricInput input_of(const Mesh& rest, const Positions& deformed) {
  MetricInput in;
  in.rest = &rest;
  in.deformed = &deformed;
  return in;
}

nlohmann::json all_metrics(const MetricInput& in, const MetricOptions& o = fast()) {
  return compute_metrics(metric_names(), in, o);
}

TEST(MetricRegistry, NamesAreUniqueAndEveryEntryIsComplete) {
  std::set<std::string> names, keys, headers;
  for (const Metric& m : metric_registry()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_FALSE(m.summary.empty()) << m.name;
    EXPECT_TRUE(m.compute) << m.name;
    EXPECT_FALSE(m.keys.empty()) << m.name;
    EXPECT_FALSE(m.null_reason_key.empty()) << m.name;
    for (const auto& k : m.keys) EXPECT_TRUE(keys.insert(k).second) << "key " << k << " of two metrics";
    for (const auto& c : m.columns) EXPECT_TRUE(headers.insert(c.header).second) << "column " << c.header;
    EXPECT_EQ(find_metric(m.name), &m);
  }
  EXPECT_EQ(find_metric("nope"), nullptr);
  // The experiment files' names (docs/design.md) and the order of the CSV columns.
  EXPECT_EQ(metric_names(), (std::vector<std::string>{"volume", "self_intersections", "distortion",
                                                      "field_distortion", "regions", "reference_error", "hausdorff",
                                                      "static_contact", "attribution"}));
  EXPECT_EQ(default_metric_names(),
            (std::vector<std::string>{"volume", "self_intersections", "distortion", "regions"}));
}

TEST(MetricRegistry, EveryMetricWritesExactlyItsDeclaredKeys) {
  const auto problem = test::cylinder_problem();
  const Positions& rest = problem->rest.V;
  for (const Metric& m : metric_registry()) {
    MetricInput in = input_of(problem->rest, rest);
    in.regions = &problem->regions;
    in.problem = problem.get();
    in.amount = 0.0;
    in.space_deformation = true;
    nlohmann::json block = nlohmann::json::object();
    m.compute(in, fast(), block);
    for (const auto& k : m.keys) EXPECT_TRUE(block.contains(k)) << m.name << " did not write " << k;
    for (const auto& [k, v] : block.items()) {
      const bool declared = std::find(m.keys.begin(), m.keys.end(), k) != m.keys.end() ||
                            k.find("_null_reason") != std::string::npos ||
                            // the level-set volumes are the volume metric's keys, computed with the field
                            (m.name == "field_distortion" && k.rfind("volume_levelset", 0) == 0);
      EXPECT_TRUE(declared) << m.name << " wrote the undeclared key " << k;
    }
    for (const auto& c : m.columns) {
      const nlohmann::json* v = json_at_path(block, c.key);
      EXPECT_TRUE(v == nullptr || v->is_number() || v->is_null()) << c.key;
    }
    if (m.summarize) {
      EXPECT_EQ(m.summarize(block).back(), '\n') << m.name;
    }
  }
}

TEST(MetricRegistry, UnrequestedMetricsAreNullWithAReason) {
  const Mesh box = test::test_box();
  const auto j = compute_metrics({"volume"}, input_of(box, box.V), fast());
  EXPECT_NEAR(j["volume_change_pct"].get<double>(), 0.0, 1e-12);
  for (const char* k : {"self_intersections_new", "flipped_faces", "field_distortion", "reference_error"})
    EXPECT_TRUE(j[k].is_null()) << k;
  EXPECT_EQ(j["self_intersections_null_reason"], "not requested");
  EXPECT_EQ(j["field_distortion_null_reason"], "not requested");
  EXPECT_TRUE(j["timing_ms"].contains("volume"));
  EXPECT_FALSE(j["timing_ms"].contains("self_intersections"));
  const std::string text = summarize_metrics(j);
  EXPECT_NE(text.find("volume"), std::string::npos);
  EXPECT_EQ(text.find("intersections"), std::string::npos);
}

TEST(MetricRegistry, RigidMotionOfABox) {
  const Mesh box = test::test_box();
  const Positions moved = test::apply(box.V, test::rigid);
  const auto j = all_metrics(input_of(box, moved));
  EXPECT_NEAR(j["volume_change_pct"].get<double>(), 0.0, 1e-10);
  EXPECT_EQ(j["self_intersections_new"], 0);
  EXPECT_EQ(j["flipped_faces"], 0);
  EXPECT_LT(j["surface_distortion"]["area_log_max"].get<double>(), 1e-12);
  for (const char* k : {"area_log_mean", "area_log_max", "conformal_mean", "conformal_p95", "conformal_max"})
    EXPECT_TRUE(j["surface_distortion"].contains(k)) << k;
  if (field_distortion_supported()) {
    for (const char* k : {"det_min", "det_max", "det_abs_err_mean", "isometric_mean", "conformal_p95", "voxels"})
      EXPECT_TRUE(j["field_distortion"].contains(k)) << k;
    EXPECT_EQ(j["field_distortion"]["extension"], "harmonic");
    EXPECT_NEAR(j["volume_levelset_change_pct"].get<double>(), 0.0, 0.5);
  }
  // Without a scenario the region checks and the reference error are null with a reason.
  EXPECT_TRUE(j["handle_rigidity_error"].is_null());
  EXPECT_TRUE(j.contains("regions_null_reason"));
  EXPECT_TRUE(j["reference_error"].is_null());
  EXPECT_TRUE(j.contains("reference_error_null_reason"));
  EXPECT_TRUE(j["hausdorff_outside_support"]["whole_mesh"].get<bool>());
}

TEST(MetricRegistry, VfsdDeformationWithRegionsAndItsOwnFlow) {
  test::CylinderCase c;
  c.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":60})";
  const auto problem = test::cylinder_problem(c);
  VfsdDeformer deformer;
  deformer.prepare(problem);
  const DeformResult r = deformer.deform(1.0);
  MetricInput in = input_of(problem->rest, r.positions);
  in.regions = &problem->regions;
  in.problem = problem.get();
  in.amount = 1.0;
  in.space_deformation = true;
  MetricOptions o = fast();
  o.vfsd_space_map = true;
  const auto j = all_metrics(in, o);
  ASSERT_FALSE(j["handle_rigidity_error"].is_null());
  EXPECT_LT(j["handle_rigidity_error"].get<double>(), 1e-12);  // H ∪ I moved in closed form
  EXPECT_EQ(j["fixed_max_displacement"].get<double>(), 0.0);   // O ∪ Fx bit-identical
  EXPECT_EQ(j["self_intersections_new"], 0);
  EXPECT_FALSE(j["surface_distortion"]["support"].is_null());
  if (field_distortion_supported()) {
    EXPECT_EQ(j["field_distortion"]["extension"], "space_map");
    EXPECT_LT(j["field_distortion"]["det_abs_err_mean"].get<double>(), 5e-3);
  }
  EXPECT_LT(std::abs(j["volume_change_pct"].get<double>()), 0.5);
  // The deformer's tolerance 1e-7 × diagonal: its path lines are that close to RK4's.
  EXPECT_LT(j["reference_error"]["max_relative"].get<double>(), 1e-5);
  EXPECT_GT(j["reference_error"]["samples"].get<int>(), 0);
  const std::string text = summarize_metrics(j);
  for (const char* s : {"intersections", "regions", "reference err.", "hausdorff"})
    EXPECT_NE(text.find(s), std::string::npos) << s;
}

TEST(MetricRegistry, OpenMeshGivesNullsWithReasons) {
  const Mesh box = test::test_box();
  const Mesh open{box.V, box.F.topRows(box.F.rows() - 2)};
  const auto j = all_metrics(input_of(open, open.V));
  EXPECT_TRUE(j["volume_rest"].is_null());
  EXPECT_TRUE(j["volume_change_pct"].is_null());
  EXPECT_TRUE(j["field_distortion"].is_null());
  EXPECT_NE(j["volume_null_reason"].get<std::string>().find("not closed"), std::string::npos);
  EXPECT_NE(j["field_distortion_null_reason"].get<std::string>().find("not closed"), std::string::npos);
  EXPECT_FALSE(j["self_intersections_rest"].is_null());  // still meaningful on an open mesh
}

TEST(MetricRegistry, InsideOutRestGivesNullVolume) {
  Mesh box = test::test_box();
  box.F.col(1).swap(box.F.col(2));
  const auto j = compute_metrics({"volume"}, input_of(box, box.V), fast());
  EXPECT_TRUE(j["volume_rest"].is_null());
  EXPECT_NE(j["volume_null_reason"].get<std::string>().find("inside-out"), std::string::npos);
}

TEST(MetricRegistry, BadInputThrowsNamingTheValue) {
  const Mesh box = test::test_box();
  const Positions fewer = box.V.topRows(box.V.rows() - 1);
  EXPECT_THROW(all_metrics(input_of(box, fewer)), InvalidInput);
  Positions nan = box.V;
  nan(7, 1) = std::nan("");
  try {
    all_metrics(input_of(box, nan));
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 7"), std::string::npos) << e.what();
  }
  const Mesh empty;
  const Positions none;
  EXPECT_THROW(all_metrics(input_of(empty, none)), InvalidInput);
  Regions wrong;
  wrong.labels.assign(3, Region::Fixed);
  MetricInput in = input_of(box, box.V);
  in.regions = &wrong;
  EXPECT_THROW(all_metrics(in), InvalidInput);
  MetricOptions o = fast();
  o.intersections.max_pairs = 0;
  EXPECT_THROW(all_metrics(input_of(box, box.V), o), InvalidInput);
  try {
    compute_metrics({"volume", "volumes"}, input_of(box, box.V), fast());
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("unknown metric 'volumes' (valid: volume, "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfsd
