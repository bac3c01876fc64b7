#include "mesh/mesh.h"

#include "mesh/normals_plan.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace vfsd {

std::vector<std::vector<int>> vertex_adjacency(const Faces& F, int num_vertices) {
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(std::max(num_vertices, 0)));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c);
      const int b = F(f, (c + 1) % 3);
      adj[a].push_back(b);
      adj[b].push_back(a);
    }
  }
  for (auto& list : adj) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return adj;
}

double bounding_box_diagonal(const Positions& V) {
  if (V.rows() < 2) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

double signed_volume(const Positions& V, const Faces& F) {
  // Sum per face, then accumulate: the triple product is exact enough and order is deterministic.
  double volume = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d x0 = V.row(F(f, 0));
    const Eigen::Vector3d x1 = V.row(F(f, 1));
    const Eigen::Vector3d x2 = V.row(F(f, 2));
    volume += x0.dot(x1.cross(x2));
  }
  return volume / 6.0;
}

Positions vertex_normals(const Positions& V, const Faces& F, int threads) {
  Positions N(V.rows(), 3);
  NormalsPlan(static_cast<int>(V.rows())).compute(V, F, N, threads);
  return N;
}

double mean_edge_length(const Positions& V, const Faces& F) {
  if (F.rows() == 0) return 0.0;
  double sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) sum += (V.row(F(f, c)) - V.row(F(f, (c + 1) % 3))).norm();
  return sum / (3.0 * static_cast<double>(F.rows()));
}

bool all_finite(const Positions& V) { return V.allFinite(); }

}  // namespace vfsd
