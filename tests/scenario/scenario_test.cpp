#include "scenario/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace vfsd {
namespace {

using ::testing::HasSubstr;
using json = nlohmann::json;

json valid_json() {
  return json::parse(R"({
    "name": "cylinder_bend",
    "mesh": "meshes/cylinder.off",
    "boundaries": {
      "k": 3,
      "inner": { "points": [[1, 0, 2.5], [0, 1, 2.5], [-1, 0, 2.5], [0, -1, 2.5]], "threshold": 0.1, "weight": 2.0 },
      "outer": { "points": [[1, 0, 1.5], [0, 1, 1.5], [-1, 0, 1.5]], "threshold": 0.2 }
    },
    "handle": { "knob": [0, 0, 4], "joint": [0, 0, 2] },
    "motion": { "type": "rotate", "axis": [1, 0, 0], "angle_deg": 90 },
    "integration": { "method": "dopri5", "tolerance": 1e-6 }
  })");
}

void expect_equal(const BoundarySpec& a, const BoundarySpec& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
  EXPECT_EQ(a.threshold, b.threshold);
  EXPECT_EQ(a.weight, b.weight);
}

void expect_equal(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.mesh, b.mesh);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.k, b.k);
  expect_equal(a.inner, b.inner);
  expect_equal(a.outer, b.outer);
  EXPECT_EQ(a.knob, b.knob);
  EXPECT_EQ(a.joint, b.joint);
  EXPECT_EQ(a.motion.type, b.motion.type);
  EXPECT_EQ(a.motion.axis, b.motion.axis);
  EXPECT_EQ(a.motion.angle_deg, b.motion.angle_deg);
  EXPECT_EQ(a.motion.offset, b.motion.offset);
  EXPECT_EQ(a.motion.knob_to, b.motion.knob_to);
  EXPECT_EQ(a.motion.quadratic_twist, b.motion.quadratic_twist);
  EXPECT_EQ(a.integration.method, b.integration.method);
  EXPECT_EQ(a.integration.tolerance, b.integration.tolerance);
  EXPECT_EQ(a.integration.steps, b.integration.steps);
}

TEST(ScenarioTest, ParsesValidScenario) {
  const Scenario s = parse_scenario(valid_json().dump(), "cases/bend.json");
  EXPECT_EQ(s.name, "cylinder_bend");
  EXPECT_EQ(s.mesh, "cases/meshes/cylinder.off");
  EXPECT_EQ(s.source, std::filesystem::path("cases/bend.json"));
  EXPECT_EQ(s.k, 3);
  ASSERT_EQ(s.inner.points.size(), 4u);
  EXPECT_EQ(s.inner.points[1], Eigen::Vector3d(0, 1, 2.5));
  EXPECT_EQ(s.inner.threshold, 0.1);
  EXPECT_EQ(s.inner.weight, 2.0);
  EXPECT_EQ(s.outer.weight, 1.0);  // default
  EXPECT_EQ(s.knob, Eigen::Vector3d(0, 0, 4));
  ASSERT_TRUE(s.joint.has_value());
  EXPECT_EQ(*s.joint, Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(s.motion.type, MotionType::Rotate);
  EXPECT_EQ(*s.motion.axis, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(*s.motion.angle_deg, 90.0);
  EXPECT_FALSE(s.motion.knob_to.has_value());
  EXPECT_EQ(s.integration.method, IntegratorType::Dopri5);
  EXPECT_EQ(s.integration.tolerance, 1e-6);
}

TEST(ScenarioTest, Defaults) {
  json j = valid_json();
  j.erase("name");
  j.erase("integration");
  j["boundaries"].erase("k");
  const Scenario s = parse_scenario(j.dump(), "dir/my_case.json");
  EXPECT_EQ(s.name, "my_case");
  EXPECT_EQ(s.k, 2);
  EXPECT_EQ(s.integration.method, IntegratorType::Dopri5);
  EXPECT_EQ(s.integration.tolerance, 1e-7);
  const Scenario t = parse_scenario(R"({"mesh":"builtin:box","boundaries":{"inner":{"points":[[0,0,1],[1,0,1],[1,1,1]],"threshold":0.1},
    "outer":{"points":[[0,0,0.5],[1,0,0.5],[1,1,0.5]],"threshold":0.1}},"handle":{"knob":[0,0,4]},
    "motion":{"type":"translate","offset":[0,1,0]}})", "");
  EXPECT_EQ(t.name, "unnamed");
  EXPECT_FALSE(t.joint.has_value());
  EXPECT_EQ(*t.motion.offset, Eigen::Vector3d(0, 1, 0));
}

TEST(ScenarioTest, MeshPathResolution) {
  json j = valid_json();
  j["mesh"] = "builtin:cylinder?segments=32&rings=40";
  EXPECT_EQ(parse_scenario(j.dump(), "a/b/s.json").mesh, "builtin:cylinder?segments=32&rings=40");
  j["mesh"] = "/abs/path/m.off";
  EXPECT_EQ(parse_scenario(j.dump(), "a/b/s.json").mesh, "/abs/path/m.off");
  j["mesh"] = "../meshes/m.off";
  EXPECT_EQ(parse_scenario(j.dump(), "a/b/s.json").mesh, "a/meshes/m.off");
  j["mesh"] = "m.off";
  EXPECT_EQ(parse_scenario(j.dump(), "/data/cases/s.json").mesh, "/data/cases/m.off");
  EXPECT_EQ(parse_scenario(j.dump(), "s.json").mesh, "m.off");
  EXPECT_EQ(parse_scenario(j.dump(), "").mesh, "m.off");
}

TEST(ScenarioTest, RoundTripAllMotionKinds) {
  std::vector<json> motions = {
      json::parse(R"({"type":"rotate","axis":[0.1,0.2,0.3],"angle_deg":-33.3333333333333})"),
      json::parse(R"({"type":"rotate","knob_to":[1,2,3.0000000000000004]})"),
      json::parse(R"({"type":"translate","offset":[0.1,0,1e-9]})"),
      json::parse(R"({"type":"translate","knob_to":[0,0,5]})"),
      json::parse(R"({"type":"twist","angle_deg":180})"),
      json::parse(R"({"type":"twist","angle_deg":45,"field":"quadratic"})"),
  };
  for (const auto& source : {std::filesystem::path("x/y/case.json"), std::filesystem::path("")}) {
    for (const json& motion : motions) {
      json j = valid_json();
      j["motion"] = motion;
      const Scenario s = parse_scenario(j.dump(), source);
      const Scenario back = parse_scenario(scenario_to_json(s), source);
      expect_equal(s, back);
    }
  }
  json j = valid_json();
  j["integration"] = json::parse(R"({"method":"rk4","steps":17})");
  const Scenario s = parse_scenario(j.dump(), "z.json");
  EXPECT_EQ(s.integration.method, IntegratorType::Rk4);
  EXPECT_EQ(s.integration.steps, 17);
  expect_equal(s, parse_scenario(scenario_to_json(s), "z.json"));
}

TEST(ScenarioTest, LoadScenarioFromFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("vfsd_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "case.json";
  std::ofstream(path) << valid_json().dump(2);
  const Scenario s = load_scenario(path);
  EXPECT_EQ(s.mesh, (dir / "meshes/cylinder.off").string());
  EXPECT_EQ(s.source, path);
  try {
    load_scenario(dir / "missing.json");
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing.json"));
    EXPECT_THAT(e.what(), HasSubstr("No such file"));
  }
  std::ofstream(dir / "broken.json") << "{\"mesh\": 1,";
  try {
    load_scenario(dir / "broken.json");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.json: JSON parse error at byte"));
  }
  std::filesystem::remove_all(dir);
}

void expect_invalid(const json& j, const std::string& key, const std::string& problem = "") {
  try {
    parse_scenario(j.dump(), "cases/s.json");
    ADD_FAILURE() << "no exception, expected key " << key;
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("cases/s.json: key '" + key + "'"));
    EXPECT_THAT(e.what(), HasSubstr(problem));
  }
}

TEST(ScenarioErrors, MessageFormat) {
  json j = valid_json();
  j["boundaries"]["inner"]["threshold"] = -1;
  try {
    parse_scenario(j.dump(), "cases/s.json");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "cases/s.json: key 'boundaries.inner.threshold': must be > 0, got -1");
  }
  try {
    parse_scenario(j.dump(), "");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("<string>: key 'boundaries.inner.threshold'"));
  }
}

TEST(ScenarioErrors, JsonSyntax) {
  try {
    parse_scenario("{\"name\": \"x\",, }", "s.json");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.json: JSON parse error at byte 14"));
  }
  try {
    parse_scenario("[1, 2]", "s.json");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.json"));
  }
}

TEST(ScenarioErrors, UnknownKeysAtEveryLevel) {
  auto with = [](auto edit) {
    json j = valid_json();
    edit(j);
    return j;
  };
  expect_invalid(with([](json& j) { j["nmae"] = "x"; }), "nmae", "unknown key");
  expect_invalid(with([](json& j) { j["boundaries"]["innr"] = json::object(); }), "boundaries.innr", "unknown key");
  expect_invalid(with([](json& j) { j["boundaries"]["inner"]["treshold"] = 1; }), "boundaries.inner.treshold");
  expect_invalid(with([](json& j) { j["handle"]["knobb"] = json::array({0, 0, 0}); }), "handle.knobb");
  expect_invalid(with([](json& j) { j["motion"]["offset"] = json::array({0, 0, 0}); }), "motion.offset");
  expect_invalid(with([](json& j) { j["integration"]["tol"] = 1; }), "integration.tol");
}

TEST(ScenarioErrors, MissingAndWrongTypes) {
  json j = valid_json();
  j.erase("mesh");
  expect_invalid(j, "mesh", "missing required key");
  j = valid_json();
  j["boundaries"]["outer"].erase("threshold");
  expect_invalid(j, "boundaries.outer.threshold", "missing");
  j = valid_json();
  j.erase("handle");
  expect_invalid(j, "handle", "missing");
  j = valid_json();
  j["handle"].erase("knob");
  expect_invalid(j, "handle.knob", "missing");
  j = valid_json();
  j.erase("motion");
  expect_invalid(j, "motion", "missing");
  j = valid_json();
  j["name"] = 5;
  expect_invalid(j, "name", "expected a string");
  j = valid_json();
  j["boundaries"]["k"] = 2.5;
  expect_invalid(j, "boundaries.k", "expected an integer");
  j = valid_json();
  j["boundaries"]["k"] = 0;
  expect_invalid(j, "boundaries.k", "must be >= 1");
  j = valid_json();
  j["handle"]["knob"] = json::array({0, 0});
  expect_invalid(j, "handle.knob", "3 numbers");
  j = valid_json();
  j["handle"]["knob"] = json::array({0, "a", 0});
  expect_invalid(j, "handle.knob[1]", "expected a number");
  j = valid_json();
  j["boundaries"] = "x";
  expect_invalid(j, "boundaries", "expected an object");
  j = valid_json();
  j["boundaries"]["inner"]["points"][2] = json::array({0, 0, "1"});
  expect_invalid(j, "boundaries.inner.points[2][2]", "expected a number, got string");
}

TEST(ScenarioTest, RefineBlockKeysAndErrors) {
  json j = valid_json();
  j["refine"] = {{"epsilon", 2e-3}, {"noise_factor", 5.0}, {"split_deformed", false}, {"coherent_steps", 40}};
  const Scenario s = parse_scenario(j.dump(), "cases/s.json");
  ASSERT_TRUE(s.refine.has_value());
  EXPECT_EQ(s.refine->coherent_steps, 40);
  EXPECT_EQ(s.refine->epsilon, 2e-3);
  EXPECT_EQ(s.refine->noise_factor, 5.0);
  EXPECT_FALSE(s.refine->split_deformed);
  const Scenario back = parse_scenario(scenario_to_json(s), "cases/s.json");  // the writer keeps them
  EXPECT_EQ(back.refine->noise_factor, 5.0);
  EXPECT_FALSE(back.refine->split_deformed);
  EXPECT_EQ(back.refine->coherent_steps, 40);
  j["refine"] = {{"epsilon", 2e-3}};
  EXPECT_EQ(parse_scenario(j.dump(), "cases/s.json").refine->coherent_steps, -1);  // auto by default
  j["refine"] = {{"fold_rounds", 3}};
  EXPECT_EQ(parse_scenario(j.dump(), "cases/s.json").refine->fold_rounds, 3);
  EXPECT_EQ(parse_scenario(scenario_to_json(parse_scenario(j.dump(), "cases/s.json")), "cases/s.json").refine->fold_rounds, 3);
  j["refine"] = {{"fold_rounds", -1}};
  expect_invalid(j, "refine.fold_rounds", "must be >= 0");
  j["refine"] = {{"coherent_steps", -2}};
  expect_invalid(j, "refine.coherent_steps", "must be -1 (auto), 0 (never)");
  j["refine"] = {{"coherent_steps", 2.5}};
  expect_invalid(j, "refine.coherent_steps", "integer");
  j["refine"] = {{"noise_factor", -1.0}};
  expect_invalid(j, "refine.noise_factor", "must be >= 0");
  j["refine"] = {{"split_deformed", 1}};
  expect_invalid(j, "refine.split_deformed", "expected true or false, got integer");
}

TEST(ScenarioTest, IntegrationStepLimits) {
  json j = valid_json();
  EXPECT_EQ(parse_scenario(j.dump(), "cases/s.json").integration.h_max, 0.25);  // IntegratorSettings' default
  EXPECT_EQ(scenario_to_json(parse_scenario(j.dump(), "cases/s.json")).find("h_max"), std::string::npos);
  j["integration"]["h_initial"] = 0.5;
  j["integration"]["h_max"] = 1.0;
  const Scenario s = parse_scenario(j.dump(), "cases/s.json");
  EXPECT_EQ(s.integration.h_initial, 0.5);
  EXPECT_EQ(s.integration.h_max, 1.0);
  const Scenario back = parse_scenario(scenario_to_json(s), "cases/s.json");
  EXPECT_EQ(back.integration.h_initial, 0.5);
  EXPECT_EQ(back.integration.h_max, 1.0);
  j["integration"]["h_max"] = 1.5;
  expect_invalid(j, "integration.h_max", "must be <= 1");
  j["integration"]["h_max"] = 0.0;
  expect_invalid(j, "integration.h_max", "must be > 0");
  j["integration"] = {{"method", "rk4"}, {"h_initial", 0.2}};
  expect_invalid(j, "integration.h_initial", "only used by method 'dopri5'");
  j["integration"] = {{"method", "dopri5"}, {"tolerance", kMinTolerance}};
  EXPECT_EQ(parse_scenario(j.dump(), "cases/s.json").integration.tolerance, kMinTolerance);
  j["integration"]["tolerance"] = 1e-30;  // accepted before, then every path line stopped below h_min
  expect_invalid(j, "integration.tolerance", "must be at least 1e-15");
}

TEST(ScenarioErrors, NonFiniteNumber) {
  const std::string text = valid_json().dump();
  std::string bad = text;
  const std::string needle = "\"threshold\":0.1";
  bad.replace(bad.find(needle), needle.size(), "\"threshold\":1e999");
  try {
    parse_scenario(bad, "n.json");
    ADD_FAILURE() << "1e999 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("n.json: JSON parse error"));
    EXPECT_THAT(e.what(), HasSubstr("1e999"));
  }
}

TEST(ScenarioErrors, PolygonsThresholdsWeights) {
  json j = valid_json();
  j["boundaries"]["inner"]["points"] = json::parse("[[0,0,0],[1,0,0]]");
  expect_invalid(j, "boundaries.inner.points", "at least 3 points");
  j = valid_json();
  j["boundaries"]["outer"]["threshold"] = 0;
  expect_invalid(j, "boundaries.outer.threshold", "must be > 0, got 0");
  j = valid_json();
  j["boundaries"]["outer"]["weight"] = -2;
  expect_invalid(j, "boundaries.outer.weight", "must be > 0");
  j = valid_json();
  j["integration"]["tolerance"] = 0;
  expect_invalid(j, "integration.tolerance", "must be > 0");
  j = valid_json();
  j["integration"] = json::parse(R"({"method":"rk4","steps":0})");
  expect_invalid(j, "integration.steps", "must be >= 1");
  j = valid_json();
  j["integration"] = json::parse(R"({"method":"euler"})");
  expect_invalid(j, "integration.method", "'dopri5' or 'rk4'");
  j = valid_json();
  j["integration"] = json::parse(R"({"method":"rk4","tolerance":1e-3})");
  expect_invalid(j, "integration.tolerance", "only used by method 'dopri5'");
}

TEST(ScenarioErrors, Motions) {
  json j = valid_json();
  j["motion"]["knob_to"] = json::array({0, 1, 0});
  expect_invalid(j, "motion.axis", "not both");
  j = valid_json();
  j["motion"] = json::parse(R"({"type":"rotate"})");
  expect_invalid(j, "motion.axis", "");
  j = valid_json();
  j["motion"]["axis"] = json::array({0, 0, 0});
  expect_invalid(j, "motion.axis", "non-zero");
  j = valid_json();
  j["motion"].erase("angle_deg");
  expect_invalid(j, "motion.angle_deg", "missing");
  j = valid_json();
  j["handle"].erase("joint");
  expect_invalid(j, "handle.joint", "rotate");
  j = valid_json();
  j["handle"].erase("joint");
  j["motion"] = json::parse(R"({"type":"twist","angle_deg":30})");
  expect_invalid(j, "handle.joint", "twist");
  j = valid_json();
  j["motion"] = json::parse(R"({"type":"twist","angle_deg":30,"field":"cubic"})");
  expect_invalid(j, "motion.field", "'rotation' or 'quadratic'");
  j = valid_json();
  j["motion"] = json::parse(R"({"type":"translate"})");
  expect_invalid(j, "motion.offset", "");
  j = valid_json();
  j["motion"] = json::parse(R"({"type":"translate","offset":[1,0,0],"knob_to":[0,0,0]})");
  expect_invalid(j, "motion.offset", "not both");
  j = valid_json();
  j["motion"] = json::parse(R"({"type":"spin"})");
  expect_invalid(j, "motion.type", "'spin'");
  j = valid_json();
  j["motion"].erase("type");
  expect_invalid(j, "motion.type", "missing");
  // Translation needs no joint.
  j = valid_json();
  j["handle"].erase("joint");
  j["motion"] = json::parse(R"({"type":"translate","knob_to":[0,0,5]})");
  EXPECT_NO_THROW(parse_scenario(j.dump(), "t.json"));
}

}  // namespace
}  // namespace vfsd

namespace vfsd {
namespace {

TEST(ScenarioTest, CentralBoundaryParsesAndRoundTrips) {
  json j = valid_json();
  j["boundaries"]["central"] = json::parse(R"({"points": [[1, 0, 2], [0, 1, 2], [-1, 0, 2]], "threshold": 0.05, "weight": 1.5})");
  j["boundaries"]["central_fraction"] = 0.4;
  const Scenario s = parse_scenario(j.dump(), "/tmp/a.json");
  ASSERT_TRUE(s.central.has_value());
  EXPECT_EQ(s.central->points.size(), 3u);
  EXPECT_EQ(s.central->threshold, 0.05);
  EXPECT_EQ(s.central->weight, 1.5);
  ASSERT_TRUE(s.central_fraction.has_value());
  EXPECT_EQ(*s.central_fraction, 0.4);
  const Scenario t = parse_scenario(scenario_to_json(s), s.source);
  ASSERT_TRUE(t.central.has_value());
  expect_equal(*s.central, *t.central);
  EXPECT_EQ(t.central_fraction, s.central_fraction);
  // "auto" and its round trip.
  j["boundaries"]["central"] = "auto";
  const Scenario a = parse_scenario(j.dump(), "/tmp/a.json");
  EXPECT_TRUE(a.central_auto);
  EXPECT_FALSE(a.central.has_value());
  EXPECT_TRUE(parse_scenario(scenario_to_json(a), a.source).central_auto);
}

void expect_refused(const json& j, const std::string& key) {
  try {
    parse_scenario(j.dump(), "s.json");
    ADD_FAILURE() << "accepted: " << j["boundaries"].dump();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr(key));
  }
}

TEST(ScenarioErrors, CentralBoundaryKeys) {
  json j = valid_json();
  j["boundaries"]["central"] = "halfway";
  expect_refused(j, "boundaries.central");
  j["boundaries"]["central"] = "auto";
  j["boundaries"]["central_fraction"] = 0.0;
  expect_refused(j, "boundaries.central_fraction");
  j["boundaries"].erase("central");
  j["boundaries"]["central_fraction"] = 0.5;
  expect_refused(j, "needs 'boundaries.central'");
  j["boundaries"].erase("central_fraction");
  j["boundaries"]["central"] = json::parse(R"({"points": [[1, 0, 2], [0, 1, 2]], "threshold": 0.05})");
  expect_refused(j, "boundaries.central.points");
}

}  // namespace
}  // namespace vfsd
