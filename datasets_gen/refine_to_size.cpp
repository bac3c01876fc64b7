#include "datasets_gen/refine_to_size.h"

#include <algorithm>

#include "core/errors.h"
#include "datasets_gen/mesh_checks.h"

namespace vfsd::datasets {

namespace {
double longest_edge(const Mesh& m) {
  double longest = 0.0;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (m.V.row(m.F(f, k)) - m.V.row(m.F(f, (k + 1) % 3))).norm());
  return longest;
}
}  // namespace

RefinedToSize refine_to_size(const Mesh& mesh, int target_vertices) {
  VFSD_CHECK(target_vertices >= 1, "refine_to_size: target_vertices must be >= 1, got ", target_vertices);
  RefinedToSize r;
  r.longest_edge_before = longest_edge(mesh);
  if (mesh.num_vertices() >= target_vertices) {
    r.mesh = mesh;
  } else {
    r.mesh = split_longest_edges(mesh, target_vertices);
    r.added_vertices = r.mesh.num_vertices() - mesh.num_vertices();
  }
  r.longest_edge_after = longest_edge(r.mesh);
  return r;
}

}  // namespace vfsd::datasets
