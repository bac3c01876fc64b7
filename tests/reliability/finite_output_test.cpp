// Issue 9, point 3: never NaN or Inf in any output. nlohmann::json writes NaN and ±Inf as null without a
// word, so every report passes require_finite_json before it is written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "core/errors.h"
#include "sweep/deformation_report.h"
#include "mesh/io.h"
#include "reliability_support.h"

namespace vfsd::reliability {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using nlohmann::json;

std::string message(const json& j) {
  try {
    require_finite_json(j, "R.json");
  } catch (const SolverFailure& e) {
    return e.what();
  }
  return "";
}

TEST(FiniteOutput, RequireFiniteJsonNamesTheKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(json{{"a", 1}, {"b", 2.5}, {"c", nullptr}, {"d", "nan"}, {"e", {1.0, 2.0}}}), "");
  EXPECT_EQ(message(json(3.0)), "");
  EXPECT_THAT(message(json{{"metrics", {{"volume_change_pct", nan}}}}),
              AllOf(HasSubstr("R.json"), HasSubstr("'metrics.volume_change_pct'"), HasSubstr("nothing written")));
  EXPECT_THAT(message(json{{"timing_ms", {{"total", inf}}}}), HasSubstr("'timing_ms.total'"));
  EXPECT_THAT(message(json{{"rows", json::array({json{{"x", 1.0}}, json{{"x", -inf}}})}}), HasSubstr("'rows[1].x'"));
  EXPECT_THAT(message(json::array({1.0, json::array({2.0, nan})})), HasSubstr("'[1][1]'"));
  EXPECT_THAT(message(json(nan)), HasSubstr("(root)"));
}

TEST(FiniteOutput, WrittenReportsAndMeshesAreFinite) {
  // End to end through the tool on extreme but valid cases: every number written is finite.
  struct Case {
    std::string name;
    CylinderScenario scenario;
  };
  std::vector<Case> cases;
  CylinderScenario zero;
  zero.angle_deg = 0;
  cases.push_back({"zero", zero});
  CylinderScenario tiny;
  tiny.scale = 1e-6;
  tiny.angle_deg = 45;
  cases.push_back({"tiny", tiny});
  CylinderScenario huge;
  huge.scale = 1e6;
  huge.motion = "translate";
  huge.offset = {0, 0, 6};
  cases.push_back({"huge", huge});
  CylinderScenario twist;
  twist.motion = "twist";
  twist.angle_deg = 540;
  cases.push_back({"twist540", twist});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path scenario = write_file(c.name + ".json", cylinder_json(c.scenario));
    const fs::path out = temp_dir() / (c.name + "_out.off"), report = temp_dir() / (c.name + "_report.json");
    const CliRun r = run_vfsd("deform " + scenario.string() + " -q -o " + out.string() + " -r " + report.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(off_file_is_finite(out));
    const json j = json::parse(read_file(report));
    EXPECT_TRUE(all_numbers_finite(j));
    // Numbers the report must carry for a closed mesh: none silently became null.
    EXPECT_TRUE(j["metrics"]["volume_rest"].is_number());
    EXPECT_TRUE(j["metrics"]["volume_change_pct"].is_number());
    EXPECT_TRUE(j["timing_ms"]["total"].is_number());
  }
}

TEST(FiniteOutput, ZeroMotionThroughTheToolWritesTheRestMeshBitExactly) {
  CylinderScenario zero;
  zero.angle_deg = 0;
  const fs::path scenario = write_file("zero_exact.json", cylinder_json(zero));
  const fs::path out = temp_dir() / "zero_exact.off";
  ASSERT_EQ(run_vfsd("deform " + scenario.string() + " -q -o " + out.string()).code, 0);
  const auto problem = cylinder_problem(zero);
  const Mesh written = read_mesh(out);
  EXPECT_TRUE((written.V.array() == problem->rest.V.array()).all());
  EXPECT_TRUE((written.F.array() == problem->rest.F.array()).all());
}

TEST(FiniteOutput, PreflightRefusalThroughTheToolNamesTheScenarioAndWritesNothing) {
  CylinderScenario c;
  c.angle_deg = 360;
  const fs::path scenario = write_file("full_turn.json", cylinder_json(c));
  const fs::path out = temp_dir() / "full_turn.off", report = temp_dir() / "full_turn_report.json";
  const CliRun r = run_vfsd("deform " + scenario.string() + " -o " + out.string() + " -r " + report.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, AllOf(HasSubstr(scenario.string()), HasSubstr("pre-flight")));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(report));
}

}  // namespace
}  // namespace vfsd::reliability
