// The experiment file: a good file parses with its defaults; every malformed field is InvalidInput
// naming the file and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "metrics/metric_registry.h"
#include "sweep/experiment_spec.h"

namespace vfsd::sweep {
namespace {

using ::testing::HasSubstr;

const char* kGood = R"({
  "name": "sweep",
  "description": "test",
  "scenarios": ["a.json", {"file": "sub/b.json", "label": "bee", "optional": true,
                           "mesh": "builtin:cylinder?segments=8&rings=4", "methods": ["membrane"],
                           "paper": {"vertices": 100, "integration_vps": 1000}}],
  "methods": ["vfsd", {"name": "membrane"}, {"name": "vfsd-glsl", "optional": true}],
  "amounts": {"from": 0, "to": 1, "steps": 4},
  "repetitions": 5,
  "metrics": ["volume"],
  "space_map": true,
  "reports": ["table1"],
  "output": "../out"
})";

TEST(ExperimentSpec, ParsesAGoodFileAndResolvesPaths) {
  const ExperimentSpec s = parse_experiment(kGood, "/x/exp/e.json");
  EXPECT_EQ(s.name, "sweep");
  ASSERT_EQ(s.scenarios.size(), 2u);
  EXPECT_EQ(s.scenarios[0].file, std::filesystem::path("/x/exp/a.json"));
  EXPECT_EQ(s.scenarios[0].label, "a");
  EXPECT_FALSE(s.scenarios[0].optional);
  EXPECT_EQ(s.scenarios[1].file, std::filesystem::path("/x/exp/sub/b.json"));
  EXPECT_EQ(s.scenarios[1].label, "bee");
  EXPECT_TRUE(s.scenarios[1].optional);
  EXPECT_EQ(*s.scenarios[1].mesh, "builtin:cylinder?segments=8&rings=4");
  EXPECT_EQ(s.scenarios[1].methods, std::vector<std::string>{"membrane"});
  EXPECT_EQ(s.scenarios[1].paper.at("integration_vps"), 1000.0);
  ASSERT_EQ(s.methods.size(), 3u);
  EXPECT_TRUE(s.methods[2].optional);
  EXPECT_EQ(s.amounts, (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(s.repetitions, 5);
  EXPECT_EQ(s.metrics, std::vector<std::string>{"volume"});
  EXPECT_TRUE(s.space_map);
  EXPECT_EQ(s.reports, (std::vector<std::string>{"summary", "table1"}));
  EXPECT_EQ(*s.output, std::filesystem::path("/x/out"));
}

TEST(ExperimentSpec, Defaults) {
  const ExperimentSpec s = parse_experiment(R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":[1]})", "e.json");
  EXPECT_EQ(s.repetitions, 3);
  EXPECT_EQ(s.metrics, (std::vector<std::string>{"volume", "self_intersections", "distortion"}));
  EXPECT_EQ(s.reports, std::vector<std::string>{"summary"});
  EXPECT_FALSE(s.space_map);
  EXPECT_FALSE(s.output.has_value());
}

struct BadCase {
  const char* json;
  const char* key;  // the key the message must name
};

class ExperimentSpecErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ExperimentSpecErrors, NamesFileAndKey) {
  const BadCase& c = GetParam();
  try {
    parse_experiment(c.json, "exp/e.json");
    FAIL() << "no exception for " << c.json;
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("exp/e.json"));
    EXPECT_THAT(e.what(), HasSubstr(std::string("key '") + c.key + "'")) << e.what();
  }
}

#define BASE R"("name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":[1])"
INSTANTIATE_TEST_SUITE_P(
    EveryKey, ExperimentSpecErrors,
    ::testing::Values(BadCase{"{" BASE R"(,"typo":1})", "typo"},
                      BadCase{R"({"scenarios":["a.json"],"methods":["vfsd"],"amounts":[1]})", "name"},
                      BadCase{R"({"name":3,"scenarios":["a.json"],"methods":["vfsd"],"amounts":[1]})", "name"},
                      BadCase{R"({"name":"n","methods":["vfsd"],"amounts":[1]})", "scenarios"},
                      BadCase{R"({"name":"n","scenarios":[],"methods":["vfsd"],"amounts":[1]})", "scenarios"},
                      BadCase{R"({"name":"n","scenarios":[3],"methods":["vfsd"],"amounts":[1]})", "scenarios[0]"},
                      BadCase{R"({"name":"n","scenarios":[{"label":"x"}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].file"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","opt":true}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].opt"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","tolerance":0}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].tolerance"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","tolerance":"1e-4"}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].tolerance"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","inner_weight":-1}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].inner_weight"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","optional":1}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].optional"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","label":"a/b"}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].label"},
                      BadCase{R"({"name":"n","scenarios":["a.json","x/a.json"],"methods":["vfsd"],"amounts":[1]})", "scenarios[1]"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","methods":["arap"]}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].methods[0]"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","paper":{"vps":1}}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].paper.vps"},
                      BadCase{R"({"name":"n","scenarios":[{"file":"a.json","mesh":7}],"methods":["vfsd"],"amounts":[1]})", "scenarios[0].mesh"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"amounts":[1]})", "methods"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":[],"amounts":[1]})", "methods"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd","vfsd"],"amounts":[1]})", "methods[1]"},
                      // an alias of a method already listed runs every cell twice
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["kelvinlet","kelvinlets"],"amounts":[1]})", "methods[1]"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":[{"name":"vfsd","x":1}],"amounts":[1]})", "methods[0].x"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":[{"optional":true}],"amounts":[1]})", "methods[0].name"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"]})", "amounts"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":[]})", "amounts"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":["x"]})", "amounts[0]"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":[1,1]})", "amounts[1]"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":{"from":0,"to":1}})", "amounts.steps"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":{"from":0,"to":1,"steps":0}})", "amounts.steps"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":{"from":0,"to":1,"steps":2,"by":1}})", "amounts.by"},
                      BadCase{R"({"name":"n","scenarios":["a.json"],"methods":["vfsd"],"amounts":3})", "amounts"},
                      BadCase{"{" BASE R"(,"repetitions":0})", "repetitions"},
                      BadCase{"{" BASE R"(,"repetitions":1.5})", "repetitions"},
                      BadCase{"{" BASE R"(,"metrics":["volume","colour"]})", "metrics[1]"},
                      BadCase{"{" BASE R"(,"metrics":"volume"})", "metrics"},
                      BadCase{"{" BASE R"(,"space_map":1})", "space_map"},
                      BadCase{"{" BASE R"(,"reports":["table2"]})", "reports[0]"},
                      BadCase{"{" BASE R"(,"output":false})", "output"}));

// An entry's "tolerance" and "inner_weight" replace the scenario's (the runner applies them).
TEST(ExperimentSpec, EntryOverridesToleranceAndInnerWeight) {
  const ExperimentSpec s = parse_experiment(
      R"({"name":"n","scenarios":["a.json",{"file":"a.json","label":"loose","tolerance":1e-4,"inner_weight":2}],
          "methods":["vfsd"],"amounts":[1]})",
      "e.json");
  EXPECT_FALSE(s.scenarios[0].tolerance.has_value());
  EXPECT_FALSE(s.scenarios[0].inner_weight.has_value());
  EXPECT_EQ(s.scenarios[1].tolerance, 1e-4);
  EXPECT_EQ(s.scenarios[1].inner_weight, 2.0);
}

TEST(ExperimentSpec, NotJsonAndMissingFile) {
  EXPECT_THROW(parse_experiment("{", "e.json"), InvalidInput);
  EXPECT_THROW(parse_experiment("[1]", "e.json"), InvalidInput);
  EXPECT_THROW(load_experiment("/nonexistent/e.json"), IoError);
}

TEST(ExperimentSpec, RepositoryExperimentsParse) {
  for (const char* f : {"comparison.json", "table1.json", "table1_synthetic.json", "table1_speed.json", "scaling.json"}) {
    const auto p = std::filesystem::path(VFSD_SOURCE_DIR) / "experiments" / f;
    if (!std::filesystem::exists(p)) continue;
    EXPECT_NO_THROW(load_experiment(p)) << p;
  }
}

// The experiment parser accepts the registry's metric names; the standalone fuzz build links its own copy
// of the list (tests/fuzz/fuzz_metric_names.cpp), which must stay the registry's.
TEST(ExperimentSpec, FuzzMetricNamesAreTheRegistrys) {
  EXPECT_EQ(known_metric_names(), metric_names());
  std::ifstream in(std::string(VFSD_SOURCE_DIR) + "/tests/fuzz/fuzz_metric_names.cpp");
  ASSERT_TRUE(in) << "tests/fuzz/fuzz_metric_names.cpp not found";
  std::stringstream text;
  text << in.rdbuf();
  const std::string body = text.str().substr(text.str().find("names = {"));
  std::vector<std::string> listed;  // the quoted names, in order
  for (std::size_t open = body.find('"'); open != std::string::npos; open = body.find('"', open + 1)) {
    const std::size_t close = body.find('"', open + 1);
    ASSERT_NE(close, std::string::npos);
    listed.push_back(body.substr(open + 1, close - open - 1));
    open = close;
  }
  EXPECT_EQ(listed, metric_names());
}

}  // namespace
}  // namespace vfsd::sweep
