// The attribution of new self-intersecting pairs and flipped faces (metrics/fold_attribution.h) on a
// constructed case: the paper-style cylinder with chosen pairs of each cause, and end to end through the
// metric registry with a vertex pushed through the opposite wall.
#include "metrics/fold_attribution.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "deform/tube_fatness.h"
#include "metrics/metric_registry.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

/// A face whose three vertices are all in `r`, the first from `start` on.
int face_in(const Problem& p, Region r, int start = 0) {
  for (int f = start; f < p.rest.num_faces(); ++f) {
    bool all = true;
    for (int k = 0; k < 3; ++k) all &= p.regions.labels[p.rest.F(f, k)] == r;
    if (all) return f;
  }
  return -1;
}

bool share_vertex(const Faces& F, int f, int g) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (F(f, i) == F(g, j)) return true;
  return false;
}

/// A face sharing an edge with f (not f).
int edge_neighbour(const Faces& F, int f) {
  for (int g = 0; g < F.rows(); ++g) {
    if (g == f) continue;
    int shared = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) shared += F(f, i) == F(g, j);
    if (shared == 2) return g;
  }
  return -1;
}

FacePair ordered(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

TEST(FoldAttribution, EachCauseOnAConstructedCase) {
  const auto p = test::cylinder_problem();
  const Faces& F = p->rest.F;
  const double diag = bounding_box_diagonal(p->rest.V);
  // Collision: a support face and a fixed face far from it.
  const int s1 = face_in(*p, Region::Support), x1 = face_in(*p, Region::Fixed);
  ASSERT_GE(s1, 0);
  ASSERT_GE(x1, 0);
  // Rest-adjacent: a second moving–static pair whose fixed face neighbours a face that is degenerate at rest.
  const int x2 = face_in(*p, Region::Fixed, x1 + 200), r1 = edge_neighbour(F, x2);
  const int s2 = face_in(*p, Region::Support, s1 + 200);
  // Discretisation and other: two adjacent support faces; one vertex of the first is moved off the flow.
  const int s3 = face_in(*p, Region::Support, s2 + 200), s4 = edge_neighbour(F, s3);
  const int s5 = face_in(*p, Region::Support, s3 + 400), s6 = edge_neighbour(F, s5);
  ASSERT_TRUE(x2 >= 0 && r1 >= 0 && s2 >= 0 && s3 >= 0 && s4 >= 0 && s5 >= 0 && s6 >= 0);
  ASSERT_FALSE(share_vertex(F, s1, x1));
  ASSERT_FALSE(share_vertex(F, s3, s5) || share_vertex(F, s4, s5) || share_vertex(F, s3, s6));
  Positions deformed = p->rest.V;
  const int moved = F(s3, 0);
  deformed(moved, 0) += 0.01 * diag;  // chord deviation of its edges: 0.005 × diag
  const std::vector<FacePair> rest_pairs = {{r1, r1}};  // degenerate at rest (CGAL's (f, f))
  const std::vector<FacePair> new_pairs = {ordered(s1, x1), ordered(s2, x2), ordered(s3, s4), ordered(s5, s6)};
  const std::vector<int> flipped = {s3};
  AttributionInput in;
  in.rest = &p->rest;
  in.deformed = &deformed;
  in.regions = &p->regions;
  in.problem = p.get();
  in.amount = 0.0;  // the flow is the identity: the deformed mesh departs from it only at `moved`
  in.space_deformation = true;
  in.rest_pairs = &rest_pairs;
  in.new_pairs = &new_pairs;
  in.flipped_faces = &flipped;
  const AttributionSettings settings;
  const FoldAttribution a = attribute_folds(in, settings);
  ASSERT_EQ(a.pairs.size(), 4u);
  EXPECT_EQ(a.pairs[0].cause, FoldCause::Collision);
  EXPECT_TRUE(a.pairs[0].static_pair);
  EXPECT_EQ(a.pairs[1].cause, FoldCause::RestAdjacent);
  EXPECT_TRUE(a.pairs[1].touches_rest);
  EXPECT_EQ(a.pairs[2].cause, FoldCause::Discretisation);
  ASSERT_TRUE(a.pairs[2].chord_deviation.has_value());
  EXPECT_NEAR(*a.pairs[2].chord_deviation, 0.005, 1e-9);
  EXPECT_TRUE(a.pairs[2].shares_vertex);
  EXPECT_EQ(a.pairs[3].cause, FoldCause::Other);
  EXPECT_NEAR(*a.pairs[3].chord_deviation, 0.0, 1e-12);
  EXPECT_EQ(a.pairs[0].regions_f + "|" + a.pairs[0].regions_g, s1 < x1 ? "support|fixed" : "fixed|support");
  EXPECT_EQ(a.pair_counts, (std::array<long long, kFoldCauses>{1, 1, 1, 1, 0}));
  EXPECT_EQ(a.pairs_by_regions.at("fixed|support"), 2);
  EXPECT_EQ(a.pairs_by_regions.at("support|support"), 2);
  ASSERT_EQ(a.flipped.size(), 1u);
  EXPECT_EQ(a.flipped[0].cause, FoldCause::Discretisation);
  // Distances and fatness from the rest vertices and the tubes.
  const Boundaries& b = p->boundaries;
  double di = 1e300, d_o = 1e300;
  for (int h : {s1, x1})
    for (int k = 0; k < 3; ++k) {
      di = std::min(di, b.inner.true_distance(p->rest.V.row(F(h, k)).transpose()));
      d_o = std::min(d_o, b.outer.true_distance(p->rest.V.row(F(h, k)).transpose()));
    }
  EXPECT_DOUBLE_EQ(*a.pairs[0].dist_inner, di);
  EXPECT_DOUBLE_EQ(*a.pairs[0].dist_outer, d_o);
  EXPECT_LT(d_o, di);  // the fixed face is nearer the outer ring
  EXPECT_DOUBLE_EQ(*a.pairs[0].fatness, tube_fatness(b.outer, b.params.t_outer));
  // The JSON keys.
  const nlohmann::json j = attribution_json(a, settings);
  EXPECT_EQ(j["attribution_pairs"]["total"], 4);
  EXPECT_EQ(j["attribution_pairs"]["collision"], 1);
  EXPECT_EQ(j["attribution_flipped"]["discretisation"], 1);
  EXPECT_FALSE(j["attribution_flipped"].contains("collision"));
  EXPECT_FALSE(j["attribution_flipped"].contains("piecewise"));
  EXPECT_EQ(j["attribution_pairs"]["piecewise"], 0);
  EXPECT_EQ(j["attribution_list"].size(), 5u);
  EXPECT_EQ(j["attribution_list"][0]["cause"], "collision");
  EXPECT_TRUE(j["attribution_chord_null_reason"].is_null());
  // The export colours faces by cause: the collision pair red, the discretisation pair blue.
  const ColoredMesh cm = attribution_highlight_mesh(F, deformed, a, rest_pairs);
  const auto colour = [&](int f) { return cm.vertex_colors[3 * f]; };
  EXPECT_EQ(colour(s1), (std::array<unsigned char, 3>{230, 30, 30}));
  EXPECT_EQ(colour(s4), (std::array<unsigned char, 3>{40, 90, 230}));
  EXPECT_EQ(colour(x2), (std::array<unsigned char, 3>{240, 160, 20}));
  EXPECT_EQ(colour(s5), (std::array<unsigned char, 3>{200, 40, 200}));
  EXPECT_EQ(colour(r1), (std::array<unsigned char, 3>{235, 215, 110}));

  // A surface solve has no flow: no chord deviations, so nothing is discretisation.
  in.space_deformation = false;
  const FoldAttribution s = attribute_folds(in, settings);
  EXPECT_FALSE(s.pairs[2].chord_deviation.has_value());
  EXPECT_EQ(s.pairs[2].cause, FoldCause::Other);
  EXPECT_EQ(s.pair_counts, (std::array<long long, kFoldCauses>{1, 1, 0, 2, 0}));
  EXPECT_FALSE(s.chord_null_reason.empty());
}

TEST(FoldAttribution, HandleFacesAwayFromTheFlowArePiecewise) {
  // The cylinder bent by 90°: near the top the flow has b < 1 and lags the rigid T_λ of the handle.
  const auto p = test::cylinder_problem();
  const Faces& F = p->rest.F;
  int h = -1;
  for (int f = 0; f < p->rest.num_faces() && h < 0; ++f) {
    bool top = true;
    for (int k = 0; k < 3; ++k) top &= p->regions.labels[F(f, k)] == Region::Handle && p->rest.V(F(f, k), 2) > 3.9;
    if (top) h = f;
  }
  const int s = face_in(*p, Region::Support);
  ASSERT_TRUE(h >= 0 && s >= 0);
  const std::vector<FacePair> none, pairs = {ordered(h, s)};
  const std::vector<int> flipped;
  AttributionInput in;
  in.rest = &p->rest;
  const Positions deformed = p->rest.V;
  in.deformed = &deformed;
  in.regions = &p->regions;
  in.problem = p.get();
  in.amount = 1.0;
  in.space_deformation = true;
  in.rest_pairs = &none;
  in.new_pairs = &pairs;
  in.flipped_faces = &flipped;
  const FoldAttribution a = attribute_folds(in);
  ASSERT_EQ(a.pairs.size(), 1u);
  ASSERT_TRUE(a.pairs[0].handle_flow_gap.has_value());
  EXPECT_GT(*a.pairs[0].handle_flow_gap, 1e-2);
  EXPECT_EQ(a.pairs[0].cause, FoldCause::Piecewise);
  // At amount 0 the flow is T_0 = identity everywhere: no gap, so the pair falls to the chord test.
  in.amount = 0.0;
  const FoldAttribution z = attribute_folds(in);
  EXPECT_NEAR(*z.pairs[0].handle_flow_gap, 0.0, 1e-12);
  EXPECT_NE(z.pairs[0].cause, FoldCause::Piecewise);
}

TEST(FoldAttribution, MetricCountsEveryNewPairOfAVertexPushedThroughTheWall) {
  const auto p = test::cylinder_problem();
  // A support vertex on the cylinder wall (R = 1, axis z) pushed through the axis to the far wall.
  int v = -1;
  for (int i = 0; i < p->rest.num_vertices() && v < 0; ++i)
    if (p->regions.labels[i] == Region::Support && std::abs(p->rest.V(i, 2) - 2.0) < 0.06) v = i;
  ASSERT_GE(v, 0);
  Positions deformed = p->rest.V;
  deformed(v, 0) *= -1.3;
  deformed(v, 1) *= -1.3;
  MetricInput in;
  in.rest = &p->rest;
  in.deformed = &deformed;
  in.regions = &p->regions;
  in.problem = p.get();
  in.amount = 0.0;
  in.space_deformation = true;
  const nlohmann::json m = compute_metrics({"self_intersections", "attribution"}, in);
  const long long n = m["self_intersections_new"].get<long long>();
  EXPECT_GT(n, 0);
  EXPECT_EQ(m["attribution_pairs"]["total"].get<long long>(), n);
  // Nothing intersects at rest and no face is static: every new pair is the moved vertex's long edges.
  EXPECT_EQ(m["attribution_pairs"]["discretisation"].get<long long>(), n);
  EXPECT_EQ(m["attribution_pairs"]["collision"].get<long long>(), 0);
  EXPECT_TRUE(m["attribution_null_reason"].is_null());
  for (const auto& e : m["attribution_list"]) {
    if (e["kind"] == "pair") {
      EXPECT_GT(e["chord_deviation"].get<double>(), 0.1);
    }
  }
}

TEST(FoldAttribution, SettingsAreValidated) {
  EXPECT_THROW((AttributionSettings{.chord_epsilon = 0.0}).validate(), InvalidInput);
  EXPECT_THROW((AttributionSettings{.max_listed = -1}).validate(), InvalidInput);
}

}  // namespace
}  // namespace vfsd
