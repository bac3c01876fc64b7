#include "datasets_gen/scenario_generator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "datasets_gen/boundary_placement.h"
#include "datasets_gen/slicing.h"
#include "deform/tube_fatness.h"
#include "deform/vfsd_deformer.h"
#include "fixtures.h"
#include "mesh/builtin.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace vfsd::datasets {
namespace {

const std::string kFinger = "builtin:capsule?radius=0.5&length=3&segments=64";

GeneratedScenario generate(const std::string& spec_text, const std::string& mesh) {
  const GeneratorSpec spec = parse_generator_spec(spec_text, "test_spec.json");
  return generate_scenario(spec, make_builtin_mesh(mesh), mesh, "refined.off");
}

TEST(ScenarioGeneratorTest, FingerBendClassifiesAndDeformsWithoutBandViolations) {
  const GeneratedScenario g = generate(test::finger_spec("finger_bend", kFinger), kFinger);
  EXPECT_FALSE(g.refined);
  EXPECT_GT(g.region_counts[2], 0);  // support
  EXPECT_GT(g.region_counts[0], 0);  // handle
  // Threshold rule: separating and thin.
  for (const auto* b : {&g.inner, &g.outer}) {
    EXPECT_GE(2 * b->threshold, 1.5 * b->edge_length * (1 - 1e-12));
    EXPECT_LE(b->threshold, 0.15 * b->radius * (1 + 1e-12));
    EXPECT_NEAR(b->radius, 0.5, 1e-2);
  }
  // Polygon points on the surface.
  EXPECT_LT(max_distance_to_surface(g.mesh, g.inner.points), 1e-9 * bounding_box_diagonal(g.mesh.V));
  // The scenario text is what vfsd reads; it deforms with 0 band violations.
  const Scenario s = parse_scenario(g.json, "finger_bend.json");
  EXPECT_EQ(s.mesh, kFinger);
  auto problem = build_problem(s);
  EXPECT_TRUE(fat_tube_warning(problem->boundaries.inner, s.inner.threshold, problem->boundaries.outer,
                               s.outer.threshold).empty());
  VfsdDeformer d;
  d.prepare(problem);
  const DeformResult r = d.deform(1.0);
  ASSERT_TRUE(r.integration.has_value());
  EXPECT_EQ(r.integration->band_violations, 0);
  EXPECT_TRUE(all_finite(r.positions));
  const double v0 = signed_volume(problem->rest.V, problem->rest.F), v1 = signed_volume(r.positions, problem->rest.F);
  EXPECT_LT(std::abs(v1 - v0) / v0, 5e-3);
}

TEST(ScenarioGeneratorTest, CoarseMeshIsRefinedNotFattened) {
  // 12 segments around a radius-0.5 finger: edges ≈ 0.26 ≫ 2 × 0.15 R, so refinement must kick in.
  const std::string coarse = "builtin:capsule?radius=0.5&length=3&segments=12";
  const GeneratedScenario g = generate(test::finger_spec("finger_coarse", coarse), coarse);
  EXPECT_TRUE(g.refined);
  EXPECT_GT(g.mesh.num_vertices(), g.rest_vertices);
  EXPECT_TRUE(g.inner.refined);
  EXPECT_GT(g.inner.edge_length_rest, 2 * 0.15 * g.inner.radius / 1.5);
  EXPECT_LE(g.inner.fatness, 0.15 + 1e-12);
  EXPECT_LE(g.outer.fatness, 0.15 + 1e-12);
  EXPECT_GE(2 * g.inner.threshold, 1.5 * g.inner.edge_length * (1 - 1e-12));
  // The refined mesh keeps the old vertices in order and the surface unchanged.
  const Mesh rest = make_builtin_mesh(coarse);
  EXPECT_TRUE(g.mesh.V.topRows(rest.num_vertices()).isApprox(rest.V));
  EXPECT_NEAR(signed_volume(g.mesh.V, g.mesh.F), signed_volume(rest.V, rest.F), 1e-12);
  EXPECT_LT(max_distance_to_surface(rest, g.inner.points), 1e-9);
  // It classifies and deforms cleanly.
  const Scenario s = parse_scenario(g.json, "finger_coarse.json");
  auto problem = build_problem(s, g.mesh);
  VfsdDeformer d;
  d.prepare(problem);
  EXPECT_EQ(d.deform(1.0).integration->band_violations, 0);
}

void expect_bad(const std::string& spec_text, const std::string& mesh, const std::string& fragment) {
  try {
    generate(spec_text, mesh);
    ADD_FAILURE() << "no exception, wanted: " << fragment;
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("spec '", 0), 0u) << what;
    EXPECT_NE(what.find("test_spec.json"), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(ScenarioGeneratorTest, BadInputRaisesWithTheSpecAndTheReason) {
  expect_bad(test::finger_spec("miss", kFinger, 30.0), kFinger, "inner boundary: the slice misses the mesh");
  const std::string far = R"({"name":"far","mesh":"x",
    "inner":{"plane":{"point":[0,0,3],"normal":[0,0,1]},"seed":[0,3,3]},
    "outer":{"plane":{"point":[0,0,1],"normal":[0,0,-1]}},
    "motion":{"type":"rotate","axis":[1,0,0],"angle_deg":30}})";
  expect_bad(far, kFinger, "seed is far from any section loop");
  expect_bad(test::finger_spec("thin", kFinger, 3.0, 1.0, R"(,"threshold_ratio":0.005)", R"(,"refine":false)"), kFinger,
             "band too thin for the mesh resolution");
  const std::string coarse = "builtin:capsule?radius=0.5&length=3&segments=12";
  expect_bad(test::finger_spec("coarse", coarse, 3.0, 1.0, "", R"(,"refine":false)"), coarse,
             "mesh too coarse for a band both thin and separating");
  expect_bad(test::finger_spec("typo", kFinger, 3.0, 1.0, "", R"(,"thresold_factor":2)"), kFinger, "unknown key");
  // Tubes that meet during the motion.
  expect_bad(test::finger_spec("touch", kFinger, 2.3, 1.7, "", ""), kFinger, "the tubes touch during the motion");
}

TEST(ScenarioGeneratorTest, ToolExitsWithTwoAndOneLine) {
  test::ScratchDir dir;
  const auto spec = dir.write("miss_spec.json", test::finger_spec("miss", kFinger, 30.0));
  const std::string cmd = std::string(VFSD_DATASETS_TOOL) + " scenarios " + spec.string() + " -o " +
                          (dir.path() / "out").string() + " 2> " + (dir.path() / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::ifstream in(dir.path() / "err.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string err = ss.str();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("spec 'miss'"), std::string::npos) << err;
  EXPECT_NE(err.find("miss_spec.json"), std::string::npos) << err;
  EXPECT_NE(err.find("misses the mesh"), std::string::npos) << err;
}

TEST(ScenarioGeneratorTest, ToolWritesAScenarioThatLoads) {
  test::ScratchDir dir;
  const auto spec = dir.write("ok_spec.json", test::finger_spec("finger_ok", kFinger));
  const std::string cmd = std::string(VFSD_DATASETS_TOOL) + " scenarios " + spec.string() + " -o " +
                          (dir.path() / "out").string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const Scenario s = load_scenario(dir.path() / "out" / "scenarios" / "finger_ok.json");
  EXPECT_EQ(s.inner.points.size(), 12u);
  EXPECT_NO_THROW(build_problem(s));
}

}  // namespace
}  // namespace vfsd::datasets
