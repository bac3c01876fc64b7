// Issue 20: Fig. 5's claim tested. The comb of datasets_gen/specs/fig5_comb_bend.json (the builtin comb
// that `vfsd_datasets shapes` writes as meshes/comb.off) bent towards its teeth by the figure's amount:
// VFSD's teeth never intersect (exact CGAL self-intersection test, and a positive gap between every two
// neighbouring teeth), while the Laplacian membrane baseline makes them intersect at the same amount, so
// the amount is far enough for the claim to mean something.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sstream>

#include "datasets_gen/generator_spec.h"
#include "datasets_gen/scenario_generator.h"
#include "datasets_gen/shapes.h"
#include "deform/vfsd_deformer.h"
#include "methods/method_registry.h"
#include "mesh/builtin.h"
#include "metrics/self_intersections.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace vfsd::datasets {
namespace {

std::shared_ptr<Problem> comb_problem() {
  const std::string path = std::string(VFSD_SOURCE_DIR) + "/datasets_gen/specs/fig5_comb_bend.json";
  const GeneratorSpec spec = load_generator_spec(path);
  const std::string mesh = builtin_spec(comb_settings());
  const GeneratedScenario g = generate_scenario(spec, make_builtin_mesh(mesh), mesh, "refined.off");
  return build_problem(parse_scenario(g.json, "scenarios/fig5_comb_bend.json"), g.mesh);
}

// The teeth: connected components of the vertices below the spine (rest y < 0), ordered along x.
std::vector<std::vector<int>> teeth(const Problem& P) {
  const int n = P.rest.num_vertices();
  std::vector<int> comp(n, -1);
  std::vector<std::vector<int>> out;
  for (int s = 0; s < n; ++s) {
    if (comp[s] >= 0 || P.rest.V(s, 1) >= -1e-9) continue;
    std::vector<int> stack{s}, members;
    comp[s] = static_cast<int>(out.size());
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      members.push_back(v);
      for (int w : P.adjacency[v])
        if (comp[w] < 0 && P.rest.V(w, 1) < -1e-9) comp[w] = comp[s], stack.push_back(w);
    }
    out.push_back(std::move(members));
  }
  const auto mean_x = [&](const std::vector<int>& t) {
    double x = 0;
    for (int v : t) x += P.rest.V(v, 0);
    return x / t.size();
  };
  std::sort(out.begin(), out.end(), [&](const auto& a, const auto& b) { return mean_x(a) < mean_x(b); });
  return out;
}

// The smallest vertex distance between neighbouring teeth (an upper bound of the surface gap, exact to
// half a lattice cell).
double min_tooth_gap(const std::vector<std::vector<int>>& t, const Positions& X) {
  double gap = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < t.size(); ++i)
    for (int a : t[i])
      for (int b : t[i + 1]) gap = std::min(gap, (X.row(a) - X.row(b)).norm());
  return gap;
}

TEST(CombClaim, VfsdTeethPressedTogetherDoNotIntersect) {
  const auto P = comb_problem();
  ASSERT_LT(P->motion.angle, 0.0) << "the bend must press the teeth together (clockwise about +z)";
  const auto T = teeth(*P);
  ASSERT_GE(T.size(), 10u);
  const double rest_gap = min_tooth_gap(T, P->rest.V);

  VfsdDeformer vfsd({.compute_normals = false});
  vfsd.prepare(P);
  const DeformResult r = vfsd.deform(1.0);
  const SelfIntersectionMetrics si = evaluate_self_intersections(P->rest, r.positions);
  ASSERT_TRUE(si.available) << si.null_reason;
  EXPECT_EQ(si.rest_pairs, 0);
  EXPECT_EQ(si.new_pairs, 0) << "VFSD's teeth intersect";
  const double gap = min_tooth_gap(T, r.positions);
  EXPECT_GT(gap, 0.0);
  // The teeth really are pressed: the tips come closer than at rest.
  EXPECT_LT(gap, rest_gap);

  auto membrane = make_deformer("membrane", {});
  membrane->prepare(P);
  const DeformResult m = membrane->deform(1.0);
  const SelfIntersectionMetrics sm = evaluate_self_intersections(P->rest, m.positions);
  ASSERT_TRUE(sm.available) << sm.null_reason;
  EXPECT_GT(sm.new_pairs, 0) << "the figure's amount is not far enough: the Laplacian membrane does not intersect";
  std::printf("[comb] %zu teeth, %.0f deg: VFSD min tooth gap %.4g (rest %.4g), 0 new pairs; membrane %lld new pairs\n",
              T.size(), P->motion.angle * 180.0 / M_PI, gap, rest_gap, sm.new_pairs);
}

}  // namespace
}  // namespace vfsd::datasets
