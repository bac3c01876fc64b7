// Flow-adaptive refinement against folds (deform/refinement.h, docs/method.md §4k): a case that folds
// without refinement folds no more with it, and the self-intersection count compares a refined mesh
// through the unrefined faces its faces lie in (Problem::face_origin), like with like.
#include <gtest/gtest.h>

#include "deform/refinement.h"
#include "deform/vfsd_deformer.h"
#include "mesh/edge_bisection.h"
#include "metrics/fold_attribution.h"
#include "metrics/self_intersections.h"
#include "metrics/surface_distortion.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

TEST(RefinedFolds, ACaseThatFoldsWithoutRefinementFoldsNoMoreWithIt) {
  // A coarse cylinder (16 × 12) twisted by 180°: its long support edges spiral, and the piecewise-linear
  // mesh between mapped vertices turns 16 faces over (measured) although the flow cannot fold.
  const auto P = test::cylinder_problem({.segments = 16, .rings = 12, .motion = R"({"type":"twist","angle_deg":180})"});
  VfsdDeformer plain;
  plain.prepare(P);
  const Positions X = plain.deform(1.0).positions;
  const SurfaceDistortion before = evaluate_surface_distortion(P->rest, X);
  const SelfIntersectionMetrics si_before = evaluate_self_intersections(P->rest, X);
  ASSERT_TRUE(si_before.available) << si_before.null_reason;
  EXPECT_GT(before.flipped_faces, 0) << "the case must fold without refinement";

  const Refinement r = refine_problem(P, {});  // the defaults: ε = 1e-3, 8 × the vertices
  const Problem& Q = *r.problem;
  EXPECT_GT(Q.rest.num_vertices(), P->rest.num_vertices());
  EXPECT_EQ(r.report.unsplittable_edges, 0);
  const SurfaceDistortion after = evaluate_surface_distortion(Q.rest, r.deformed);
  const SelfIntersectionMetrics si = evaluate_self_intersections(Q.rest, r.deformed, {}, &Q.face_origin);
  ASSERT_TRUE(si.available) << si.null_reason;
  EXPECT_EQ(after.flipped_faces, 0) << "unrefined: " << before.flipped_faces;
  EXPECT_EQ(si.new_pairs, 0) << "unrefined: " << si_before.new_pairs;
  // The refined problem deforms to the same positions (what vfsd-refined and `vfsd deform --refine` report).
  VfsdDeformer d;
  d.prepare(r.problem);
  EXPECT_LT((d.deform(1.0).positions - r.deformed).cwiseAbs().maxCoeff(), 1e-12);
}

/// A support vertex at mid-height (z nearest 2) and a handle vertex (z nearest 3.9) of the cylinder.
int vertex_near(const Problem& P, Region want, double z) {
  int best = -1;
  for (int v = 0; v < P.rest.num_vertices(); ++v)
    if (P.regions.labels[v] == want && (best < 0 || std::abs(P.rest.V(v, 2) - z) < std::abs(P.rest.V(best, 2) - z)))
      best = v;
  return best;
}

bool moves_with_flow(const Problem& P, const Faces& F, int f) {
  bool rigid = true, fixed = true;
  for (int c = 0; c < 3; ++c) {
    const Region r = P.regions.labels[F(f, c)];
    rigid = rigid && (r == Region::Handle || r == Region::InnerBand);
    fixed = fixed && (r == Region::OuterBand || r == Region::Fixed);
  }
  return !rigid && !fixed;
}

TEST(RefinedFolds, FoldFacesAreThoseOfNewPairsThatMoveWithTheFlow) {
  // Push a support vertex and a handle vertex through the opposite wall: both make new pairs; only the
  // support's can be refined (handle faces move rigidly, whatever the mesh).
  const auto P = test::cylinder_problem({.segments = 16, .rings = 12});
  Positions X = P->rest.V;
  for (int v : {vertex_near(*P, Region::Support, 2.0), vertex_near(*P, Region::Handle, 3.9)}) {
    ASSERT_GE(v, 0);
    X(v, 0) *= -1.6;
    X(v, 1) *= -1.6;
  }
  std::vector<int> origin(static_cast<std::size_t>(P->rest.num_faces()));
  for (int f = 0; f < P->rest.num_faces(); ++f) origin[static_cast<std::size_t>(f)] = f;
  const SelfIntersectionMetrics si = evaluate_self_intersections(P->rest, X, {}, &origin);
  const std::vector<int> faces = refinable_fold_faces(P->rest, X, origin, P->regions.labels);
  ASSERT_FALSE(faces.empty());
  EXPECT_EQ(faces.size() % 2, 0u);
  EXPECT_LT(static_cast<long long>(faces.size() / 2), si.new_pairs) << "the handle's pairs are left out";
  for (int f : faces) EXPECT_TRUE(moves_with_flow(*P, P->rest.F, f)) << "face " << f;
  EXPECT_TRUE(refinable_fold_faces(P->rest, P->rest.V, origin, P->regions.labels).empty());
}

TEST(RefinedFolds, TheFoldCriterionSplitsWhatItsFinderReportsForAtMostFoldRounds) {
  // A finder that reports the faces around one support vertex (in the current refined mesh) for its first
  // `calls` calls: the criterion splits their candidate edges once the other criteria mark nothing.
  const auto P = test::cylinder_problem({.segments = 16, .rings = 20});
  const int v = vertex_near(*P, Region::Support, 2.0);
  const auto finder = [v](int calls, int* made) {
    return [v, calls, made](const Mesh& rest, const Positions&, const std::vector<int>&, const std::vector<Region>&) {
      std::vector<int> faces;
      if ((*made)++ >= calls) return faces;
      for (int f = 0; f < rest.num_faces(); ++f)
        if (rest.F(f, 0) == v || rest.F(f, 1) == v || rest.F(f, 2) == v) faces.push_back(f);
      return faces;
    };
  };
  const RefineSettings s{.epsilon = 1e-3, .max_vertices = 100000};
  const Refinement plain = refine_problem(P, s);
  EXPECT_EQ(plain.report.fold_rounds_run, 0);
  EXPECT_EQ(plain.report.fold_faces_left, -1);  // no finder: never called
  int made = 0;
  const Refinement once = refine_problem(P, s, {}, finder(1, &made));
  EXPECT_EQ(once.report.fold_rounds_run, 1);
  EXPECT_EQ(once.report.fold_faces_left, 0);
  EXPECT_EQ(once.report.stop_reason, plain.report.stop_reason);
  long long fold_marks = 0;
  for (const RefineRound& x : once.report.rounds) fold_marks += x.marked_fold;
  EXPECT_GT(fold_marks, 0);
  EXPECT_GT(once.problem->rest.num_vertices(), plain.problem->rest.num_vertices());
  const auto degree = [v](const Faces& F) {
    int n = 0;
    for (int f = 0; f < F.rows(); ++f) n += F(f, 0) == v || F(f, 1) == v || F(f, 2) == v;
    return n;
  };
  EXPECT_GT(degree(once.problem->rest.F), degree(plain.problem->rest.F)) << "the reported faces were split";
  const double v0 = signed_volume(P->rest.V, P->rest.F);
  EXPECT_LT(std::abs(signed_volume(once.problem->rest.V, once.problem->rest.F) - v0) / std::abs(v0), 1e-12);
  VfsdDeformer d;
  d.prepare(once.problem);
  EXPECT_LT((d.deform(1.0).positions - once.deformed).cwiseAbs().maxCoeff(), 1e-12);
  // A finder that always reports faces is stopped by fold_rounds; 0 turns the criterion off.
  made = 0;
  RefineSettings two = s;
  two.fold_rounds = 2;
  const Refinement capped = refine_problem(P, two, {}, finder(1000, &made));
  EXPECT_EQ(capped.report.fold_rounds_run, 2);
  EXPECT_GT(capped.report.fold_faces_left, 0);
  made = 0;
  RefineSettings off = s;
  off.fold_rounds = 0;
  const Refinement none = refine_problem(P, off, {}, finder(1000, &made));
  EXPECT_EQ(made, 0);
  EXPECT_EQ(none.problem->rest.F, plain.problem->rest.F);
}

TEST(RefinedFolds, FaceOriginsTileTheUnrefinedFaces) {
  const auto P = test::cylinder_problem({.segments = 16, .rings = 20});
  const Refinement r = refine_problem(P, {.epsilon = 1e-3, .max_vertices = 100000});
  const Problem& Q = *r.problem;
  ASSERT_EQ(static_cast<Eigen::Index>(Q.face_origin.size()), Q.rest.num_faces());
  ASSERT_EQ(Q.origin_faces.rows(), P->rest.num_faces());
  EXPECT_TRUE((Q.origin_faces.array() == P->rest.F.array()).all());
  // The areas of the faces lying in one unrefined face add up to its area, and each lies in its plane.
  std::vector<double> area(static_cast<std::size_t>(P->rest.num_faces()), 0.0);
  const auto face_area = [](const Positions& V, const Faces& F, int f) {
    return 0.5 * (V.row(F(f, 1)) - V.row(F(f, 0))).cross(V.row(F(f, 2)) - V.row(F(f, 0))).norm();
  };
  for (int f = 0; f < Q.rest.num_faces(); ++f) {
    const int o = Q.face_origin[static_cast<std::size_t>(f)];
    ASSERT_GE(o, 0);
    ASSERT_LT(o, P->rest.num_faces());
    area[static_cast<std::size_t>(o)] += face_area(Q.rest.V, Q.rest.F, f);
  }
  for (int o = 0; o < P->rest.num_faces(); ++o)
    EXPECT_NEAR(area[static_cast<std::size_t>(o)], face_area(P->rest.V, P->rest.F, o), 1e-12) << o;
}

TEST(RefinedFolds, AnIntersectionPresentAtRestIsNotNewOnARefinedMesh) {
  // Two triangles crossing at rest: A on z = 0, B in the plane x = c crossing A along y ∈ [0.5, 3].
  Mesh m;
  m.V.resize(6, 3);
  m.V << 0, 0, 0, 4, 0, 0, 0, 4, 0, 1, 0.5, -1, 1, 0.5, 1, 1, 3, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 3, 4, 5;
  // Three rounds of bisecting every edge, composing the origins (as the refinement does).
  std::vector<int> origin = {0, 1};
  for (int round = 0; round < 3; ++round) {
    const EdgeFaces ef = edge_faces(m.F);
    std::vector<std::uint64_t> all;
    for (const auto& [k, f] : ef) all.push_back(k);
    const Bisection b = bisect_edges(m, longest_edge_closure(m.V, m.F, ef, all));
    std::vector<int> o(b.face_parents.size());
    for (std::size_t j = 0; j < o.size(); ++j) o[j] = origin[static_cast<std::size_t>(b.face_parents[j])];
    origin = std::move(o);
    m = b.mesh;
  }
  ASSERT_EQ(static_cast<Eigen::Index>(origin.size()), m.num_faces());
  // "Deformed": B moved to x = 2.5; it still crosses A (y ∈ [0.5, 1.5]), through other faces of the refined A.
  Positions X = m.V;
  for (int f = 0; f < m.num_faces(); ++f)
    if (origin[static_cast<std::size_t>(f)] == 1)
      for (int k = 0; k < 3; ++k) X(m.F(f, k), 0) = 2.5;  // A and B share no vertex
  const SelfIntersectionMetrics by_face = evaluate_self_intersections(m, X);
  const SelfIntersectionMetrics by_origin = evaluate_self_intersections(m, X, {}, &origin);
  ASSERT_TRUE(by_face.available && by_origin.available);
  EXPECT_GT(by_face.rest_pairs, 0);
  EXPECT_GT(by_face.new_pairs, 0) << "the moved intersection crosses other small faces";
  EXPECT_EQ(by_origin.new_pairs, 0) << "the same two unrefined faces intersected at rest";
  EXPECT_EQ(by_origin.deformed_pairs, by_face.deformed_pairs);
  // Without the rest pair the same deformed pairs are new: B moved away at rest never touched A.
  Mesh apart = m;
  for (int f = 0; f < m.num_faces(); ++f)
    if (origin[static_cast<std::size_t>(f)] == 1)
      for (int k = 0; k < 3; ++k) apart.V(m.F(f, k), 2) = m.V(m.F(f, k), 2) + 5.0;
  const SelfIntersectionMetrics from_apart = evaluate_self_intersections(apart, X, {}, &origin);
  EXPECT_EQ(from_apart.rest_pairs, 0);
  EXPECT_EQ(from_apart.new_pairs, by_face.deformed_pairs);
  const std::vector<int> too_few = {0};
  EXPECT_THROW(evaluate_self_intersections(m, X, {}, &too_few), InvalidInput);
}

TEST(RefinedFolds, MidpointsThatCannotBeIntegratedAreUnsplittableNotAFailure) {
  // At max_steps = the most steps any vertex's path line takes, midpoints in steeper places exceed it:
  // those edges stay unsplit (counted, with the reason), the refinement completes, and the refined mesh
  // deforms at the same settings.
  auto P = test::cylinder_problem({.segments = 16, .rings = 20});
  std::vector<int> support;
  for (int v = 0; v < P->rest.num_vertices(); ++v)
    if (P->regions.labels[v] == Region::Support) support.push_back(v);
  Positions out = P->rest.V;
  std::vector<PathStats> stats(support.size());
  std::vector<unsigned char> violation(support.size());
  integrate_vfsd_path_lines(*P, P->motion, P->rest.V, support, out, stats, violation, {});
  int most = 0;
  for (const PathStats& s : stats) most = std::max(most, s.accepted + s.rejected);
  P->integration.max_steps = most;
  const Refinement r = refine_problem(P, {.epsilon = 2e-4, .max_vertices = 100000});
  EXPECT_GT(r.report.unsplittable_edges, 0) << "no midpoint needed more than " << most << " steps";
  EXPECT_NE(r.report.unsplittable_reason.find("more than"), std::string::npos) << r.report.unsplittable_reason;
  EXPECT_GT(r.problem->rest.num_vertices(), P->rest.num_vertices());
  VfsdDeformer d;
  d.prepare(r.problem);
  EXPECT_LT((d.deform(1.0).positions - r.deformed).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace vfsd
