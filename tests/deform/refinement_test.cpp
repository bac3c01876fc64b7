// Flow-adaptive refinement (deform/refinement.h): terminates, conforming, rest geometry kept, regions of
// new vertices from the continuous region function, and the refined mesh deforms as the refinement said.
#include "deform/refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "deform/refined_vfsd_deformer.h"
#include "mesh/edge_bisection.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

std::shared_ptr<Problem> coarse_cylinder() { return test::cylinder_problem({.segments = 16, .rings = 20}); }

void expect_closed_manifold(const Mesh& m) {
  std::map<std::pair<int, int>, int> half;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) ++half[{m.F(f, c), m.F(f, (c + 1) % 3)}];
  int bad = 0;
  for (const auto& [e, n] : half) bad += n != 1 || half.count({e.second, e.first}) != 1;
  EXPECT_EQ(bad, 0) << "half-edges without exactly one opposite (T-junctions or flipped faces)";
}

TEST(Refinement, TerminatesConformingWithTheRestGeometryAndRegions) {
  const auto P = coarse_cylinder();
  const Refinement r = refine_problem(P, {.epsilon = 1e-3, .max_vertices = 100000});
  const Problem& Q = *r.problem;
  const int n = P->rest.num_vertices();
  EXPECT_EQ(r.report.stop_reason, "converged");
  EXPECT_LE(r.report.epsilon_reached, 1e-3);
  EXPECT_GT(Q.rest.num_vertices(), n);
  long long added = 0;
  for (const RefineRound& x : r.report.rounds) added += x.added;
  EXPECT_EQ(added, Q.rest.num_vertices() - n);
  EXPECT_EQ(r.report.rounds.back().added, 0);
  expect_closed_manifold(Q.rest);
  const double v0 = signed_volume(P->rest.V, P->rest.F);
  EXPECT_LT(std::abs(signed_volume(Q.rest.V, Q.rest.F) - v0) / std::abs(v0), 1e-12);
  // Original vertices first, same index, place and region.
  EXPECT_TRUE((Q.rest.V.topRows(n).array() == P->rest.V.array()).all());
  for (int v = 0; v < n; ++v) EXPECT_EQ(Q.regions.labels[v], P->regions.labels[v]) << v;
  // New vertices: the bands are the tubes; no face joins regions a band separates.
  const Boundaries& b = Q.boundaries;
  for (int v = n; v < Q.rest.num_vertices(); ++v) {
    const Eigen::Vector3d x = Q.rest.V.row(v);
    EXPECT_EQ(Q.regions.labels[v] == Region::InnerBand, b.inner.value(x) <= b.params.t_inner) << v;
    EXPECT_EQ(Q.regions.labels[v] == Region::OuterBand, b.outer.value(x) <= b.params.t_outer) << v;
  }
  int counted = 0;
  for (int c = 0; c < 5; ++c) counted += Q.regions.counts[c];
  EXPECT_EQ(counted, Q.rest.num_vertices());
  for (int f = 0; f < Q.rest.num_faces(); ++f) {
    bool has[5] = {};
    for (int c = 0; c < 3; ++c) has[static_cast<int>(Q.regions.labels[Q.rest.F(f, c)])] = true;
    EXPECT_FALSE((has[0] && has[2]) || (has[2] && has[4]) || (has[0] && has[4])) << "face " << f;
  }
  // The refined problem deforms at λ = 1 to what the refinement measured (path lines depend on their start only).
  VfsdDeformer d;
  d.prepare(r.problem);
  const DeformResult full = d.deform(1.0);
  EXPECT_LT((full.positions - r.deformed).cwiseAbs().maxCoeff(), 1e-12);
  // Every chord is now within ε of the flow image of its midpoint.
  const EdgeFaces ef = edge_faces(Q.rest.F);
  int checked = 0;
  for (const auto& [k, faces] : ef) {
    const MeshEdge e = MeshEdge::from_key(k);
    if (Q.regions.labels[e.a] != Region::Support || Q.regions.labels[e.b] != Region::Support) continue;
    if (++checked % 7) continue;  // a sample: one path line each
    Positions mid(1, 3);
    mid.row(0) = 0.5 * (Q.rest.V.row(e.a) + Q.rest.V.row(e.b));
    Positions out = mid;
    std::vector<PathStats> st(1);
    std::vector<unsigned char> vi(1);
    integrate_vfsd_path_lines(Q, Q.motion, mid, {0}, out, st, vi, {});
    const double dev = (out.row(0) - 0.5 * (full.positions.row(e.a) + full.positions.row(e.b))).norm();
    EXPECT_LE(dev, 1e-3 * Q.bbox_diagonal * (1 + 1e-9)) << e.a << "-" << e.b;
  }
  EXPECT_GT(checked, 100);
}

TEST(Refinement, StopsAtTheVertexBudget) {
  const auto P = coarse_cylinder();
  const int n = P->rest.num_vertices();
  const Refinement r = refine_problem(P, {.epsilon = 1e-4, .max_vertices = n + 60});
  EXPECT_EQ(r.report.stop_reason, "budget");
  EXPECT_LE(r.problem->rest.num_vertices(), n + 60);
  EXPECT_GT(r.problem->rest.num_vertices(), n);
  EXPECT_GT(r.report.epsilon_reached, 1e-4);
  expect_closed_manifold(r.problem->rest);
}

TEST(Refinement, IdentityMotionAddsNothing) {
  const auto P = test::cylinder_problem({.segments = 16, .rings = 20, .motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":0})"});
  const Refinement r = refine_problem(P, {});
  EXPECT_EQ(r.problem->rest.num_vertices(), P->rest.num_vertices());
  EXPECT_EQ(r.report.stop_reason, "converged");
}

TEST(Refinement, MeasuresItsNoiseFloorAndSplitsNoRelativeOrNormalEdgeBelowIt) {
  const auto P = coarse_cylinder();
  const Refinement r = refine_problem(P, {.epsilon = 1e-3, .max_vertices = 100000});
  // The measured error of the λ = 1 map: above zero, far below ε, and the floor is factor × it.
  EXPECT_GT(r.report.integration_noise, 0.0);
  EXPECT_LT(r.report.integration_noise, 1e-4);
  EXPECT_DOUBLE_EQ(r.report.noise_floor, 20.0 * r.report.integration_noise);
  // A floor above every edge leaves only the chord criterion: the same mesh as the chord criterion alone.
  const Refinement high =
      refine_problem(P, {.epsilon = 1e-3, .max_vertices = 100000, .noise_factor = 1e12, .coherent_steps = 0});
  const Refinement chord = refine_problem(P, {.epsilon = 1e-3, .max_vertices = 100000, .relative = 0.0,
                                              .normal_angle_deg = 0.0});
  EXPECT_EQ(high.problem->rest.num_vertices(), chord.problem->rest.num_vertices());
  EXPECT_EQ(high.problem->rest.F, chord.problem->rest.F);
  long long relative_or_normal = 0;
  for (const RefineRound& x : high.report.rounds) relative_or_normal += x.marked_relative + x.marked_normal;
  EXPECT_EQ(relative_or_normal, 0);
  if (r.problem->rest.num_vertices() > chord.problem->rest.num_vertices()) {
    EXPECT_GT(high.report.floored_edges, 0);  // the criteria wanted more: the floor held them back
    EXPECT_EQ(high.report.stop_reason, "noise_floor");
  }
}

TEST(Refinement, RunsANoiseLimitedRefinementAgainOnOneStepSequence) {
  // A floor above every edge makes the adaptive run noise-limited whenever the relative and normal
  // criteria want more than the chord one; the coherent re-run integrates with RK4 (one step sequence
  // for every path line, no floor), and the refined problem keeps that integrator.
  const auto P = coarse_cylinder();
  const RefineSettings floored{.epsilon = 1e-3, .max_vertices = 20000, .noise_factor = 1e12, .coherent_steps = 0};
  const Refinement adaptive = refine_problem(P, floored);
  ASSERT_EQ(adaptive.report.stop_reason, "noise_floor");
  EXPECT_EQ(adaptive.report.coherent_rk4_steps, 0);
  EXPECT_EQ(adaptive.problem->integration.method, Integrator::Dopri5);
  RefineSettings autos = floored;
  autos.coherent_steps = -1;
  const Refinement c = refine_problem(P, autos);
  const int steps = c.report.coherent_rk4_steps;
  EXPECT_TRUE(steps == 25 || steps == 50 || steps == 100 || steps == 200 || steps == 400) << steps;
  // The smallest candidate as accurate on the noise sample as the adaptive run.
  EXPECT_GT(c.report.coherent_error, 0.0);
  EXPECT_LE(c.report.coherent_error, c.report.integration_noise);
  EXPECT_DOUBLE_EQ(c.report.integration_noise, adaptive.report.integration_noise);
  EXPECT_EQ(c.problem->integration.method, Integrator::Rk4);
  EXPECT_EQ(c.problem->integration.rk4_steps, steps);
  EXPECT_EQ(c.report.noise_floor, 0.0);
  EXPECT_EQ(c.report.floored_edges, 0);
  EXPECT_NE(c.report.stop_reason, "noise_floor");
  EXPECT_EQ(c.report.adaptive_vertices, adaptive.problem->rest.num_vertices());
  EXPECT_EQ(c.report.adaptive_floored_edges, adaptive.report.floored_edges);
  EXPECT_GE(c.report.ms, c.report.adaptive_ms);
  // Without the floor the relative and normal criteria split what the floor held back.
  EXPECT_GT(c.problem->rest.num_vertices(), adaptive.problem->rest.num_vertices());
  expect_closed_manifold(c.problem->rest);
  const double v0 = signed_volume(P->rest.V, P->rest.F);
  EXPECT_LT(std::abs(signed_volume(c.problem->rest.V, c.problem->rest.F) - v0) / std::abs(v0), 1e-12);
  // The refined problem deforms to what the refinement measured, with its RK4.
  VfsdDeformer d;
  d.prepare(c.problem);
  EXPECT_LT((d.deform(1.0).positions - c.deformed).cwiseAbs().maxCoeff(), 1e-12);
  // A given step count is used as given; a refinement that is not noise-limited keeps DOPRI5.
  autos.coherent_steps = 30;
  EXPECT_EQ(refine_problem(P, autos).problem->integration.rk4_steps, 30);
  // Against a DOPRI5 run 1e5 times tighter no candidate is as accurate: no re-run, the adaptive result stays.
  auto tight = std::make_shared<Problem>(*P);
  tight->integration.atol *= 1e-5;
  tight->integration.h_min *= 1e-5;
  autos.coherent_steps = -1;
  const Refinement kept = refine_problem(tight, autos);
  EXPECT_EQ(kept.report.stop_reason, "noise_floor");
  EXPECT_EQ(kept.report.coherent_rk4_steps, 0);
  EXPECT_GT(kept.report.coherent_error, kept.report.integration_noise);
  EXPECT_EQ(kept.problem->integration.method, Integrator::Dopri5);
  const Refinement plain = refine_problem(P, {.epsilon = 1e-3, .max_vertices = 20000});
  EXPECT_NE(plain.report.stop_reason, "noise_floor");
  EXPECT_EQ(plain.report.coherent_rk4_steps, 0);
  EXPECT_EQ(plain.problem->integration.method, Integrator::Dopri5);
}

TEST(Refinement, CutsFacesAcrossTheirDeformedLength) {
  // With split_deformed, every face of a refined mesh is a child of a cut along its parent's longest
  // deformed edge; so the deformed faces come out less elongated than when cutting by rest length.
  const auto P = coarse_cylinder();
  const auto worst_aspect = [](const Refinement& r) {
    const Positions& X = r.deformed;
    const Faces& F = r.problem->rest.F;
    std::vector<double> aspect;
    for (int f = 0; f < F.rows(); ++f) {
      if (r.problem->regions.labels[F(f, 0)] != Region::Support) continue;
      double longest = 0.0;
      for (int c = 0; c < 3; ++c) longest = std::max(longest, (X.row(F(f, c)) - X.row(F(f, (c + 1) % 3))).norm());
      const double area2 = (X.row(F(f, 1)) - X.row(F(f, 0))).cross(X.row(F(f, 2)) - X.row(F(f, 0))).norm();
      aspect.push_back(longest * longest / area2);
    }
    std::sort(aspect.begin(), aspect.end());
    return aspect[aspect.size() * 99 / 100];
  };
  const Refinement by_deformed = refine_problem(P, {.epsilon = 1e-3, .max_vertices = 100000});
  const Refinement by_rest = refine_problem(P, {.epsilon = 1e-3, .max_vertices = 100000, .split_deformed = false});
  EXPECT_TRUE(by_deformed.report.settings.split_deformed);
  expect_closed_manifold(by_deformed.problem->rest);
  // Measured: p99 of longest² / (2 area) 77 with deformed cuts against 177 with rest cuts.
  EXPECT_LT(worst_aspect(by_deformed), 0.75 * worst_aspect(by_rest));
  const double v0 = signed_volume(P->rest.V, P->rest.F);
  EXPECT_LT(std::abs(signed_volume(by_deformed.problem->rest.V, by_deformed.problem->rest.F) - v0) / std::abs(v0), 1e-12);
}

TEST(Refinement, RejectsInvalidSettings) {
  const auto P = coarse_cylinder();
  EXPECT_THROW(refine_problem(P, {.epsilon = 0.0}), InvalidInput);
  EXPECT_THROW(refine_problem(P, {.epsilon = std::nan("")}), InvalidInput);
  EXPECT_THROW(refine_problem(P, {.max_vertices = -1}), InvalidInput);
  EXPECT_THROW(refine_problem(P, {.normal_angle_deg = 180.0}), InvalidInput);
  EXPECT_THROW(refine_problem(P, {.noise_factor = -1.0}), InvalidInput);
  EXPECT_THROW(refine_problem(P, {.coherent_steps = -2}), InvalidInput);
  EXPECT_THROW(refine_problem(P, {.fold_rounds = -1}), InvalidInput);
}

TEST(RefinedVfsdDeformer, DeformsTheRefinedMeshForEveryAmount) {
  const auto P = coarse_cylinder();
  RefinedVfsdDeformer d(std::make_unique<VfsdDeformer>(), RefineSettings{.epsilon = 2e-3}, {});
  EXPECT_EQ(d.result_problem(), nullptr);
  d.prepare(P);
  ASSERT_NE(d.result_problem(), nullptr);
  ASSERT_NE(d.refinement(), nullptr);
  const int nv = d.result_problem()->rest.num_vertices();
  EXPECT_EQ(d.refinement()->vertices_after, nv);
  for (double a : {0.0, 0.5, 1.0}) EXPECT_EQ(d.deform(a).positions.rows(), nv) << a;
  EXPECT_EQ(d.method(), "vfsd-refined");
}

}  // namespace
}  // namespace vfsd
