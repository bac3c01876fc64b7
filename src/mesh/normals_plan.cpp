#include "mesh/normals_plan.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace vfsd {

NormalsPlan::NormalsPlan(int num_vertices) : all_(true), num_vertices_(num_vertices) {}

NormalsPlan::NormalsPlan(const Faces& F, const std::vector<int>& group)
    : all_(false), num_vertices_(static_cast<int>(group.size())) {
  std::vector<unsigned char> planned(group.size(), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int g0 = group[F(f, 0)], g1 = group[F(f, 1)], g2 = group[F(f, 2)];
    if (g0 < 0 || g0 != g1 || g0 != g2)  // a free corner, or corners of different rigid motions
      for (int c = 0; c < 3; ++c) planned[F(f, c)] = 1;
  }
  slot_.assign(group.size(), -1);
  for (int v = 0; v < num_vertices_; ++v)
    if (planned[v]) {
      slot_[v] = static_cast<int>(vertices_.size());
      vertices_.push_back(v);
    }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (planned[F(f, 0)] || planned[F(f, 1)] || planned[F(f, 2)]) faces_.push_back(static_cast<int>(f));
}

void NormalsPlan::compute(const Positions& V, const Faces& F, Positions& N, int threads) const {
  const int count = all_ ? num_vertices_ : static_cast<int>(vertices_.size());
  const Eigen::Index nf = all_ ? F.rows() : static_cast<Eigen::Index>(faces_.size());
  const auto slot = [&](int v) { return all_ ? v : slot_[v]; };
  const auto vertex = [&](int k) { return all_ ? k : vertices_[k]; };
  const auto face = [&](Eigen::Index i) { return all_ ? i : static_cast<Eigen::Index>(faces_[i]); };
  // Part p owns the planned vertices with slots [lo, hi) and adds, over the faces in face order, the normals
  // of its corners: each sum has the one-part order. A part reads every face but forms only its own.
  const int available = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  const int parts = count < kParallelNormalsVertices ? 1 : std::clamp(available, 1, 16);
  const auto part = [&](int p) {
    const long long lo = static_cast<long long>(count) * p / parts, hi = static_cast<long long>(count) * (p + 1) / parts;
    for (long long k = lo; k < hi; ++k) N.row(vertex(static_cast<int>(k))).setZero();
    const auto mine = [&](int v) {
      const int s = slot(v);
      return s >= lo && s < hi;
    };
    for (Eigen::Index i = 0; i < nf; ++i) {
      const Eigen::Index f = face(i);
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
    for (long long k = lo; k < hi; ++k) {
      const int v = vertex(static_cast<int>(k));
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
}

}  // namespace vfsd
