#include "baselines/constraint_split.h"

#include <algorithm>

#include "baselines/laplacian_operators.h"
#include "core/errors.h"
#include "core/timer.h"
#include "mesh/validate.h"

namespace vfsd {

int require_labelled_problem(const Problem* problem, const std::string& method) {
  VFSD_CHECK(problem != nullptr, method, ": no problem given");
  const int n = problem->rest.num_vertices();
  VFSD_CHECK(static_cast<int>(problem->regions.labels.size()) == n, method, ": ", problem->regions.labels.size(),
             " region labels for ", n, " vertices");
  return n;
}

ConstraintSplit split_constraints(const Problem& problem, const std::string& method) {
  const Mesh& mesh = problem.rest;
  const int n = require_labelled_problem(&problem, method);
  VFSD_CHECK(static_cast<int>(problem.adjacency.size()) == n, method, ": adjacency has ", problem.adjacency.size(),
             " entries for ", n, " vertices");
  ConstraintSplit s;
  s.free_index.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    if (problem.regions.labels[v] == Region::Support) {
      s.free_index[v] = static_cast<int>(s.free.size());
      s.free.push_back(v);
    } else if (problem.regions.is_rigid(v)) {
      s.rigid.push_back(v);
    } else {
      s.fixed.push_back(v);
    }
  }
  const MeshReport report = analyze_mesh(mesh);
  VFSD_CHECK(report.non_manifold_edges == 0, method, ": the mesh has ", report.non_manifold_edges,
             " non-manifold edges (more than two faces on an edge): cotangent weights and one-rings are undefined");
  if (s.free.empty()) {
    VFSD_CHECK(s.rigid.empty() || s.fixed.empty(), method, ": empty support region: ", s.rigid.size(),
               " vertices move with the handle and ", s.fixed.size(),
               " stay fixed, but no vertex is free to connect them (the mesh would tear)");
    return s;
  }
  // Degenerate faces near the support make the cotangent weights (and one-ring fits) blow up.
  std::vector<char> near(n, 0);
  for (int v : s.free) {
    near[v] = 1;
    for (int u : problem.adjacency[v]) near[u] = 1;
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!near[mesh.F(f, 0)] && !near[mesh.F(f, 1)] && !near[mesh.F(f, 2)]) continue;
    Faces one(1, 3);
    one.row(0) = mesh.F.row(f);
    if (first_degenerate_face(mesh.V, one) >= 0)
      VFSD_THROW(InvalidInput, method, ": face ", f, " (vertices ", mesh.F(f, 0), ", ", mesh.F(f, 1), ", ",
                 mesh.F(f, 2), ") next to the support is degenerate (zero area): its cotangent weights are not finite");
  }
  // Every connected component of S must touch a constrained vertex.
  std::vector<char> seen(n, 0);
  std::vector<int> stack;
  for (int seed : s.free) {
    if (seen[seed]) continue;
    bool touches = false;
    int size = 0;
    stack.assign(1, seed);
    seen[seed] = 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++size;
      for (int u : problem.adjacency[v]) {
        if (s.free_index[u] < 0) {
          touches = true;
        } else if (!seen[u]) {
          seen[u] = 1;
          stack.push_back(u);
        }
      }
    }
    VFSD_CHECK(touches, method, ": a support component of ", size, " vertices (containing vertex ", seed,
               ") touches no constrained vertex (H, I, O or Fx): the system is rank deficient");
  }
  return s;
}

Positions constrained_positions(const Problem& problem, const ConstraintSplit& split, double amount) {
  Positions X = problem.rest.V;
  const RigidMotion motion = problem.motion.scaled(amount);
  motion.apply_rows(split.rigid, problem.rest.V, X);
  return X;
}

void finish_result(DeformResult& result, const Problem& problem, bool normals, const std::string& method) {
  if (normals) {
    Stopwatch watch;
    result.normals = vertex_normals(result.positions, problem.rest.F);
    result.normals_ms = watch.elapsed_ms();
  }
  require_finite_result(result, method);
}

}  // namespace vfsd
