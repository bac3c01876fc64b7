#include "mesh/mesh.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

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
  Positions N = Positions::Zero(V.rows(), 3);
  const Eigen::Index nv = V.rows(), nf = F.rows();
  // Each part owns a contiguous range of vertices and adds, over all faces in face order, the normals of
  // the corners in its range: every vertex's sum is formed in the order of the one-part loop, so the result
  // is bit-identical for any number of parts. A part reads all of F but forms only its faces' normals.
  const int available = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  const int parts = nv < kParallelNormalsVertices ? 1 : std::clamp(available, 1, 16);
  const auto part = [&](int p) {
    const Eigen::Index lo = nv * p / parts, hi = nv * (p + 1) / parts;
    const auto mine = [&](int v) { return v >= lo && v < hi; };
    for (Eigen::Index f = 0; f < nf; ++f) {
      const int i0 = F(f, 0), i1 = F(f, 1), i2 = F(f, 2);
      const bool m0 = mine(i0), m1 = mine(i1), m2 = mine(i2);
      if (!(m0 || m1 || m2)) continue;
      const Eigen::Vector3d x0 = V.row(i0), x1 = V.row(i1), x2 = V.row(i2);
      // The unnormalised cross product is twice the area times the unit normal: area weighting.
      const Eigen::RowVector3d n = (x1 - x0).cross(x2 - x0).transpose();
      if (m0) N.row(i0) += n;
      if (m1) N.row(i1) += n;
      if (m2) N.row(i2) += n;
    }
    for (Eigen::Index v = lo; v < hi; ++v) {
      const double len = N.row(v).norm();
      if (len > 0.0) N.row(v) /= len;
    }
  };
  if (parts == 1) {
    part(0);
  } else if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(0, parts, part); });
  } else {
    tbb::parallel_for(0, parts, part);
  }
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
