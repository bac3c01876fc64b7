// Scene building (render/scene_builder.h) without GL: what a scenario puts into the scene (region
// colours, tubes, knob, joint), how a deformed mesh moves the inner tube and the knob, the default
// heat-map ranges (vfsd::percentile, type 7), the camera choices, and errors naming the fault.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/errors.h"
#include "mesh/builtin.h"
#include "render/scene_builder.h"
#include "scenario/problem_builder.h"

namespace vfsd::render {
namespace {

using ::testing::HasSubstr;

SceneInput box_scenario_input() {
  const Scenario s = load_scenario(std::string(VFSD_SOURCE_DIR) + "/experiments/scenarios/box_bend90.json");
  std::shared_ptr<const Problem> problem = build_problem(s);
  SceneInput in;
  in.rest = problem->rest;
  in.scenario = SceneScenario{problem, s.knob, s.joint};
  return in;
}

bool same_colour(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

template <class F>
void expect_invalid_input(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InvalidInput (expected one naming '" << needle << "')";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr(needle));
  }
}

TEST(SceneBuilder, ScenarioGivesRegionColoursTubesKnobAndJoint) {
  const SceneInput in = box_scenario_input();
  const Scene scene = build_scene(in, SceneSettings{});
  const Regions& regions = in.scenario->problem->regions;
  ASSERT_EQ(scene.vertex_colors.size(), regions.labels.size());
  EXPECT_TRUE(same_colour(scene.vertex_colors[regions.knob_vertex], region_color(Region::Handle)));
  EXPECT_FALSE(scene.colorbar);
  ASSERT_EQ(scene.tubes.size(), 2u);
  EXPECT_TRUE(same_colour(scene.tubes[0].color, kInnerBoundaryColor));
  EXPECT_EQ(scene.tubes[1].points, in.scenario->problem->boundaries.outer.points());
  ASSERT_EQ(scene.sticks.size(), 1u);
  EXPECT_TRUE(scene.sticks[0].a.isApprox(in.scenario->knob));
  ASSERT_EQ(scene.spheres.size(), 1u);  // the joint, drawn over the mesh
  EXPECT_TRUE(scene.spheres[0].always_visible);

  SceneSettings bare;
  bare.overlays.boundaries = false;
  bare.coloring.by = ColorBy::None;
  const Scene plain = build_scene(in, bare);
  EXPECT_TRUE(plain.tubes.empty() && plain.sticks.empty() && plain.spheres.empty());
  EXPECT_TRUE(plain.vertex_colors.empty());
}

TEST(SceneBuilder, DeformedMeshMovesInnerTubeAndKnobByTheAmount) {
  SceneInput in = box_scenario_input();
  const Problem& p = *in.scenario->problem;
  in.deformed = in.rest.V;  // the positions do not matter for the overlays
  SceneSettings settings;
  settings.overlays.amount = 0.5;
  const Scene scene = build_scene(in, settings);
  const RigidMotion half = p.motion.scaled(0.5);
  EXPECT_TRUE(scene.tubes[0].points[0].isApprox(half.apply(p.boundaries.inner.points()[0])));
  EXPECT_TRUE(scene.sticks[0].a.isApprox(half.apply(in.scenario->knob)));
  EXPECT_EQ(scene.tubes[1].points, p.boundaries.outer.points());  // the outer tube stays
}

TEST(SceneBuilder, DefaultHeatRangesInterpolatePercentilesAndDropNonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const HeatRange d = default_heat_range(Quantity::Distortion, {1.0, 3.0, nan});
  EXPECT_DOUBLE_EQ(d.lo, 1.0);
  EXPECT_DOUBLE_EQ(d.hi, 1.0 + 0.98 * 2.0);  // type 7; the nearest rank would give 1 (then 1.01)
  const HeatRange a = default_heat_range(Quantity::Area, {1.0, 1.5});
  EXPECT_DOUBLE_EQ(a.lo, 1.0 - 0.49);
  EXPECT_DOUBLE_EQ(a.hi, 1.0 + 0.49);
  const HeatRange x = default_heat_range(Quantity::Displacement, {0.0, 10.0});
  EXPECT_DOUBLE_EQ(x.hi, 9.9);
  EXPECT_DOUBLE_EQ(default_heat_range(Quantity::Displacement, {nan}).hi, 1e-9);  // nothing finite: minimum width
}

TEST(SceneBuilder, HeatMapHasColourBarWithRangeAndMap) {
  SceneInput in;
  in.rest = make_box(BoxSettings{.size_x = 1, .size_y = 1, .size_z = 1, .nx = 2, .ny = 2, .nz = 2});
  in.deformed = in.rest.V * 2.0;
  SceneSettings settings;
  settings.coloring.by = ColorBy::Area;
  settings.coloring.range = HeatRange{0.5, 4.5};
  const Scene scene = build_scene(in, settings);
  ASSERT_TRUE(scene.colorbar);
  EXPECT_EQ(scene.colorbar->map, ColorMap::Diverging);
  EXPECT_EQ(scene.colorbar->lo, 0.5);
  EXPECT_EQ(scene.colorbar->hi, 4.5);
  EXPECT_EQ(scene.vertex_colors.size(), static_cast<std::size_t>(in.rest.num_vertices()));
}

TEST(SceneBuilder, CameraExplicitOrFittedToChosenPoints) {
  SceneInput in;
  in.rest = make_box(BoxSettings{.size_x = 1, .size_y = 1, .size_z = 1, .nx = 2, .ny = 2, .nz = 2});
  SceneSettings settings;
  settings.framing.eye = Eigen::Vector3d(5, 0, 0);
  settings.framing.target = Eigen::Vector3d(0, 0, 1);
  Scene scene = build_scene(in, settings);
  EXPECT_EQ(scene.camera.eye, Eigen::Vector3d(5, 0, 0));
  EXPECT_EQ(scene.camera.target, Eigen::Vector3d(0, 0, 1));

  SceneSettings fitted;
  fitted.framing.fit_points = Positions(2, 3);
  *fitted.framing.fit_points << 10, 10, 10, 12, 10, 10;
  scene = build_scene(in, fitted);
  EXPECT_TRUE(scene.camera.target.isApprox(Eigen::Vector3d(11, 10, 10)));
}

TEST(SceneBuilder, ErrorsNameTheFault) {
  SceneInput mesh_only;
  mesh_only.rest = make_box(BoxSettings{.size_x = 1, .size_y = 1, .size_z = 1, .nx = 2, .ny = 2, .nz = 2});
  SceneSettings labels;
  labels.coloring.by = ColorBy::Labels;
  expect_invalid_input([&] { build_scene(mesh_only, labels); }, "labels");
  SceneSettings area;
  area.coloring.by = ColorBy::Area;
  expect_invalid_input([&] { build_scene(mesh_only, area); }, "deformed");
  SceneSettings moving;
  moving.framing.fit = FitTo::Moving;
  expect_invalid_input([&] { build_scene(mesh_only, moving); }, "moving");
  SceneSettings eye_only;
  eye_only.framing.eye = Eigen::Vector3d(1, 2, 3);
  expect_invalid_input([&] { build_scene(mesh_only, eye_only); }, "target");
  SceneInput wrong = mesh_only;
  wrong.deformed = Positions::Zero(3, 3);
  expect_invalid_input([&] { build_scene(wrong, SceneSettings{}); }, "3 vertices");
  expect_invalid_input([] { parse_color_by("bogus"); }, "bogus");
  expect_invalid_input([] { parse_fit_to("sideways"); }, "sideways");
  EXPECT_EQ(parse_color_by("area"), ColorBy::Area);
  EXPECT_EQ(parse_fit_to("moving"), FitTo::Moving);
}

}  // namespace
}  // namespace vfsd::render
