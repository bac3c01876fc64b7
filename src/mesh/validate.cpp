#include "mesh/validate.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/errors.h"

namespace vfsd {

void validate_mesh(const Mesh& mesh, const std::string& what) {
  VFSD_CHECK(mesh.num_vertices() > 0, what, ": empty mesh (no vertices)");
  VFSD_CHECK(mesh.num_faces() > 0, what, ": empty mesh (no faces)");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    VFSD_CHECK(mesh.V.row(v).allFinite(), what, ": vertex ", v, " has a non-finite coordinate (",
               mesh.V(v, 0), ", ", mesh.V(v, 1), ", ", mesh.V(v, 2), ")");
  }
  const int n = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int i = mesh.F(f, c);
      VFSD_CHECK(i >= 0 && i < n, what, ": face ", f, " has vertex index ", i, " outside [0, ", n, ")");
    }
    VFSD_CHECK(mesh.F(f, 0) != mesh.F(f, 1) && mesh.F(f, 1) != mesh.F(f, 2) && mesh.F(f, 0) != mesh.F(f, 2),
               what, ": face ", f, " repeats a vertex index (", mesh.F(f, 0), ", ", mesh.F(f, 1), ", ",
               mesh.F(f, 2), ")");
  }
}

namespace {

/// Minimal union-find with path halving.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

MeshReport analyze_mesh(const Mesh& mesh) {
  MeshReport r;
  r.vertices = mesh.num_vertices();
  r.faces = mesh.num_faces();
  const auto nv = static_cast<std::size_t>(r.vertices);
  const auto nf = static_cast<std::size_t>(r.faces);

  const double diag = bounding_box_diagonal(mesh.V);
  const double min_area = 1e-14 * diag * diag;
  for (std::size_t f = 0; f < nf; ++f) {
    const Eigen::Vector3d x0 = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d x1 = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d x2 = mesh.V.row(mesh.F(f, 2));
    if (0.5 * (x1 - x0).cross(x2 - x0).norm() < min_area) ++r.degenerate_faces;
  }

  // Edges: sort (key) pairs, count runs, so each undirected edge is counted once.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) edges.push_back(edge_key(mesh.F(f, c), mesh.F(f, (c + 1) % 3)));
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const std::size_t count = j - i;
    if (count == 1) ++r.boundary_edges;
    if (count > 2) ++r.non_manifold_edges;
    i = j;
  }

  // Incident faces per vertex (CSR layout).
  std::vector<std::size_t> offset(nv + 1, 0);
  for (std::size_t f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) ++offset[static_cast<std::size_t>(mesh.F(f, c)) + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<std::size_t> incident(offset.back());
  {
    std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
      for (int c = 0; c < 3; ++c) incident[fill[static_cast<std::size_t>(mesh.F(f, c))]++] = f;
  }

  // Fans: faces around v are joined when they share an edge (v, w), i.e. another vertex w. The
  // union-find is local to each star so that joins made at other vertices do not leak in.
  std::unordered_map<int, std::size_t> first_slot_with;
  std::vector<std::size_t> local_parent;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t begin = offset[v], end = offset[v + 1];
    if (begin == end) {
      ++r.isolated_vertices;
      continue;
    }
    const std::size_t deg = end - begin;
    local_parent.resize(deg);
    std::iota(local_parent.begin(), local_parent.end(), 0);
    const auto find = [&](std::size_t x) {
      while (local_parent[x] != x) x = local_parent[x] = local_parent[local_parent[x]];
      return x;
    };
    first_slot_with.clear();
    for (std::size_t k = 0; k < deg; ++k) {
      const std::size_t f = incident[begin + k];
      for (int c = 0; c < 3; ++c) {
        const int w = mesh.F(f, c);
        if (static_cast<std::size_t>(w) == v) continue;
        const auto [it, inserted] = first_slot_with.emplace(w, k);
        if (!inserted) local_parent[find(it->second)] = find(k);
      }
    }
    std::size_t roots = 0;
    for (std::size_t k = 0; k < deg; ++k)
      if (find(k) == k) ++roots;
    if (roots > 1) ++r.non_manifold_vertices;
  }

  // Components: vertices joined through faces; isolated vertices are not components.
  DisjointSets comps(nv);
  for (std::size_t f = 0; f < nf; ++f) {
    comps.unite(static_cast<std::size_t>(mesh.F(f, 0)), static_cast<std::size_t>(mesh.F(f, 1)));
    comps.unite(static_cast<std::size_t>(mesh.F(f, 1)), static_cast<std::size_t>(mesh.F(f, 2)));
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (offset[v + 1] > offset[v] && comps.find(v) == v) ++r.components;
  return r;
}

}  // namespace vfsd
