#include "mesh/edge_bisection.h"

#include <algorithm>
#include <deque>
#include <unordered_set>

#include "core/errors.h"

namespace vfsd {

EdgeFaces edge_faces(const Faces& F) {
  EdgeFaces out;
  out.reserve(static_cast<std::size_t>(F.rows()) * 2);
  for (int f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) out[MeshEdge::of(F(f, c), F(f, (c + 1) % 3)).key()].push_back(f);
  return out;
}

int longest_edge_corner(const Positions& V, const Faces& F, int f) {
  int best = 0;
  double best_len = -1.0;
  std::uint64_t best_key = 0;
  for (int c = 0; c < 3; ++c) {
    const int u = F(f, c), v = F(f, (c + 1) % 3);
    const double len = (V.row(u) - V.row(v)).squaredNorm();
    const std::uint64_t key = MeshEdge::of(u, v).key();
    if (len > best_len || (len == best_len && key < best_key)) {
      best = c;
      best_len = len;
      best_key = key;
    }
  }
  return best;
}

std::vector<std::uint64_t> longest_edge_closure(const Positions& V, const Faces& F, const EdgeFaces& edges,
                                                std::vector<std::uint64_t> marked) {
  std::unordered_set<std::uint64_t> in(marked.begin(), marked.end());
  std::deque<std::uint64_t> queue(in.begin(), in.end());
  while (!queue.empty()) {
    const std::uint64_t k = queue.front();
    queue.pop_front();
    const auto it = edges.find(k);
    VFSD_CHECK(it != edges.end(), "longest-edge closure: edge (", MeshEdge::from_key(k).a, ", ",
               MeshEdge::from_key(k).b, ") is not an edge of the mesh");
    for (int f : it->second) {
      const int c = longest_edge_corner(V, F, f);
      const std::uint64_t l = MeshEdge::of(F(f, c), F(f, (c + 1) % 3)).key();
      if (in.insert(l).second) queue.push_back(l);
    }
  }
  std::vector<std::uint64_t> out(in.begin(), in.end());
  std::sort(out.begin(), out.end());
  return out;
}

Bisection bisect_edges(const Mesh& mesh, const std::vector<std::uint64_t>& closed, const Positions* lengths) {
  const Positions& L = lengths ? *lengths : mesh.V;
  VFSD_CHECK(L.rows() == mesh.V.rows(), "bisect_edges: ", L.rows(), " length positions for ", mesh.V.rows(),
             " vertices");
  const int n = mesh.num_vertices();
  std::unordered_map<std::uint64_t, int> mid;
  mid.reserve(closed.size() * 2);
  Bisection out;
  out.parents.reserve(closed.size());
  for (std::size_t i = 0; i < closed.size(); ++i) {
    mid.emplace(closed[i], n + static_cast<int>(i));
    out.parents.push_back(MeshEdge::from_key(closed[i]));
  }
  out.mesh.V.resize(n + static_cast<Eigen::Index>(closed.size()), 3);
  out.mesh.V.topRows(n) = mesh.V;
  for (std::size_t i = 0; i < closed.size(); ++i) {
    const MeshEdge e = out.parents[i];
    out.mesh.V.row(n + static_cast<Eigen::Index>(i)) = 0.5 * (mesh.V.row(e.a) + mesh.V.row(e.b));
  }
  const auto midpoint = [&](int u, int v) {
    const auto it = mid.find(MeshEdge::of(u, v).key());
    return it == mid.end() ? -1 : it->second;
  };
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(static_cast<std::size_t>(mesh.num_faces()) + 2 * closed.size());
  const auto emit = [&](int f, int i, int j, int k) {
    faces.emplace_back(i, j, k);
    out.face_parents.push_back(f);
  };
  out.face_parents.reserve(faces.capacity());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int c = longest_edge_corner(L, mesh.F, f);
    const int p = mesh.F(f, c), q = mesh.F(f, (c + 1) % 3), o = mesh.F(f, (c + 2) % 3);
    const int m = midpoint(p, q);
    const int m_qo = midpoint(q, o), m_op = midpoint(o, p);
    if (m < 0) {
      VFSD_CHECK(m_qo < 0 && m_op < 0, "bisect_edges: face ", f, " has a marked edge but its longest edge (", p,
                 ", ", q, ") is not marked (the set is not closed)");
      emit(f, mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
      continue;
    }
    // (p, m, o) and (m, q, o) keep the orientation of (p, q, o); each is cut again along its marked side.
    if (m_op >= 0) {
      emit(f, p, m, m_op);
      emit(f, m, o, m_op);
    } else {
      emit(f, p, m, o);
    }
    if (m_qo >= 0) {
      emit(f, m, q, m_qo);
      emit(f, m, m_qo, o);
    } else {
      emit(f, m, q, o);
    }
  }
  out.mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) out.mesh.F.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  return out;
}

}  // namespace vfsd
