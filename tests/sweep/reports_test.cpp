// The Markdown reports of an experiment folder from synthetic records: table1.md's vertices per
// second next to the paper's figures, and scaling.md's fitted exponents.
#include "sweep/reports.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sweep/experiment_spec.h"

namespace vfsd::sweep {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;

/// A complete ok record of `scenario` × `method` with `vertices` vertices and the given timings.
json record(const std::string& scenario, const std::string& method, double vertices, std::vector<double> deform_ms,
            std::vector<double> normals_ms, double setup_ms = 10.0) {
  std::vector<double> sorted = deform_ms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];  // odd counts in these tests
  std::vector<double> ns = normals_ms;
  std::sort(ns.begin(), ns.end());
  json r;
  r["cell"] = {{"scenario", scenario}, {"method", method}, {"amount", 1.0}, {"boundary_points", 23}};
  r["status"] = "ok";
  r["error"] = nullptr;
  const json reference = {{"max_relative", 3.1e-6}, {"samples", 42}};
  r["report"] = {{"vertices", vertices}, {"metrics", {{"reference_error", reference}}}};
  const json deform = {{"median", median}, {"min", sorted.front()}, {"max", sorted.back()}, {"all", deform_ms}};
  r["timing"] = {{"setup_ms", setup_ms},
                 {"deform_ms", deform},
                 {"normals_ms", {{"median", ns[ns.size() / 2]}, {"all", normals_ms}}}};
  return r;
}

ExperimentSpec spec_of(const std::string& text) { return parse_experiment(text, "/x/e.json"); }

TEST(Reports, Table1PrintsVerticesPerSecondNextToThePaper) {
  const ExperimentSpec spec = spec_of(R"({"name":"t1","scenarios":[{"file":"box.json","label":"box",
      "paper":{"vertices":47296,"integration_vps":788267,"normals_vps":647890}}, "leg.json"],
      "methods":["vfsd","vfsd-glsl"],"amounts":[1],"repetitions":3,"reports":["table1"]})");
  // 100,000 vertices in 10 ms = 10,000,000 v/s; the range comes from the slowest and fastest repetition.
  const std::vector<json> records = {record("box", "vfsd", 100000, {10.0, 20.0, 8.0}, {2.0, 2.0, 2.0})};
  const std::string md = table1_markdown(spec, records);
  EXPECT_THAT(md,
              HasSubstr("| box | 100,000 / 47,296 | 23 | vfsd | 1 | 10,000,000 [5,000,000–12,500,000] | 788,267 | 13× |"));
  // Integration + normals: 100,000 / (10 + 2) ms; range over the per-repetition sums 10, 22, 12.
  EXPECT_THAT(md, HasSubstr("| 8,333,333 [4,545,455–10,000,000] | 647,890 | 13× |"));
  EXPECT_THAT(md, HasSubstr("3.1e-06 (42 vertices)"));
  // Cells without a record are listed, not silently dropped.
  EXPECT_THAT(md, HasSubstr("No record"));
  EXPECT_THAT(md, HasSubstr("box × vfsd-glsl"));
  EXPECT_THAT(md, HasSubstr("leg × vfsd"));
}

TEST(Reports, Table1ShowsFailedCellsWithTheirError) {
  const ExperimentSpec spec = spec_of(R"({"name":"t1","scenarios":["box.json"],"methods":["vfsd"],"amounts":[1]})");
  json failed = record("box", "vfsd", 1000, {1.0}, {1.0});
  failed["status"] = "failed";
  failed["error"] = "pre-flight | tubes touch";
  const std::string md = table1_markdown(spec, {failed});
  EXPECT_THAT(md, HasSubstr("failed: pre-flight / tubes touch"));  // '|' would break the table
  EXPECT_THAT(md, Not(HasSubstr("No record")));
}

TEST(Reports, ScalingFitsTheExponent) {
  const ExperimentSpec spec = spec_of(R"({"name":"s","scenarios":["a.json","b.json","c.json"],
      "methods":["vfsd"],"amounts":[1],"reports":["scaling"]})");
  // frame time ∝ V^1 (1, 2, 4 ms for 1k, 2k, 4k vertices), setup ∝ V^2.
  const std::vector<json> records = {record("a", "vfsd", 1000, {1.0}, {0.1}, 1.0),
                                     record("b", "vfsd", 2000, {2.0}, {0.1}, 4.0),
                                     record("c", "vfsd", 4000, {4.0}, {0.1}, 16.0)};
  const std::string md = scaling_markdown(spec, records);
  EXPECT_THAT(md, HasSubstr("## vfsd"));
  EXPECT_THAT(md, HasSubstr("Fitted exponent: setup p = 2.00, frame p = 1.00 (3 sizes)."));
  // amount, vertices, support (absent in these records), setup, frame [range], + normals, vertices/s
  EXPECT_THAT(md, HasSubstr("| b | 1 | 2,000 | – | 4.0 | 2.0 [2.0–2.0] | 2.1 | 1,000,000 |"));
}

TEST(Reports, FitExponentNeedsTwoPositivePairs) {
  EXPECT_NEAR(fit_exponent({1, 10, 100}, {3, 30, 300}), 1.0, 1e-12);
  EXPECT_NEAR(fit_exponent({1, 2, 4}, {1, 8, 64}), 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(fit_exponent({1}, {1})));
  EXPECT_TRUE(std::isnan(fit_exponent({1, 0}, {1, 5})));  // zero is dropped: one pair left
  EXPECT_NEAR(fit_exponent({10, 100}, {3, 300}), 2.0, 1e-12);
  EXPECT_NEAR(fit_exponent({1000, 2000}, {1, 4}), 2.0, 1e-12);  // exactly kMinFitSpan apart
}

TEST(Reports, NoExponentOverSizesCloserThanAFactorTwo) {
  // Two 1M-vertex rows of different meshes (experiments/scaling_1m.json) gave p = 3812 before.
  EXPECT_TRUE(std::isnan(fit_exponent({1000000, 1000450}, {122.0, 22.0})));
  EXPECT_TRUE(std::isnan(fit_exponent({1000, 1999}, {1, 4})));
  const ExperimentSpec spec = spec_of(R"({"name":"s","scenarios":["cyl.json","leg.json"],
      "methods":["vfsd"],"amounts":[1],"reports":["scaling"]})");
  const std::vector<json> records = {record("cyl", "vfsd", 1000450, {123.0}, {0.1}, 80.0),
                                               record("leg", "vfsd", 1000000, {22.0}, {0.1}, 110.0)};
  const std::string md = scaling_markdown(spec, records);
  EXPECT_THAT(md, HasSubstr("Fitted exponent: none (2 sizes, 1,000,000–1,000,450 vertices"));
  EXPECT_THAT(md, Not(HasSubstr("setup p =")));
}

TEST(Reports, ScalingFitsEachAmountOverDistinctSizes) {
  const ExperimentSpec spec = spec_of(R"({"name":"s","scenarios":["a.json","a2.json","b.json"],
      "methods":["vfsd"],"amounts":[0.5,1],"reports":["scaling"]})");
  std::vector<json> records;
  // a and a2 have the same size: one point. Frame ∝ V at λ = 1 and ∝ V² at λ = 0.5.
  for (const auto& [label, v] : std::vector<std::pair<std::string, double>>{{"a", 1000}, {"a2", 1000}, {"b", 4000}})
    for (const double amount : {0.5, 1.0}) {
      const double f = amount == 1.0 ? v / 1000 : (v / 1000) * (v / 1000);
      json r = record(label, "vfsd", v, {f}, {0.1}, 1.0);
      r["cell"]["amount"] = amount;
      r["report"]["regions"] = {{"support", v / 4}};
      records.push_back(r);
    }
  const std::string md = scaling_markdown(spec, records);
  EXPECT_THAT(md, HasSubstr("Fitted exponent at λ = 0.5: setup p = 0.00, frame p = 2.00 (2 sizes)."));
  EXPECT_THAT(md, HasSubstr("Fitted exponent at λ = 1: setup p = 0.00, frame p = 1.00 (2 sizes)."));
  EXPECT_THAT(md, HasSubstr("| b | 0.5 | 4,000 | 1,000 | 1.0 | 16.0 [16.0–16.0] | 16.1 | 250,000 |"));
}

}  // namespace
}  // namespace vfsd::sweep
