#include "deform/jacobian_normals.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "core/errors.h"
#include "core/progress.h"
#include "core/timer.h"
#include "deform/flow_gradient.h"
#include "deform/problem_field.h"

namespace vfsd {

namespace {

/// F of `points` with the closed forms on H ∪ I ∪ O ∪ Fx and `integrate(i, F[i])` for each support point,
/// in parallel.
template <class Integrate>
std::vector<Eigen::Matrix3d> gradients(const RigidMotion& motion, const Positions& points,
                                       const std::vector<Region>& labels, int threads, Integrate&& integrate) {
  VFSD_ASSERT(static_cast<Eigen::Index>(labels.size()) == points.rows());
  const int n = static_cast<int>(points.rows());
  std::vector<Eigen::Matrix3d> F(n, Eigen::Matrix3d::Identity());
  if (motion.is_identity()) return F;
  const Eigen::Matrix3d R = motion.rotation_at(1.0);
  std::vector<int> support;
  for (int i = 0; i < n; ++i) {
    if (labels[i] == Region::Handle || labels[i] == Region::InnerBand) F[i] = R;
    else if (labels[i] == Region::Support) support.push_back(i);
  }
  if (support.empty()) return F;
  auto work = [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k != r.end(); ++k) integrate(support[k], F[support[k]]);
    progress_advance(r.size());
  };
  const tbb::blocked_range<int> all(0, static_cast<int>(support.size()), 32);
  const ProgressPhase phase("Jacobian normals", static_cast<std::int64_t>(support.size()));
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(all, work); });
  } else {
    tbb::parallel_for(all, work);
  }
  return F;
}

/// gradients() of the VFSD flow of `motion`: `integrate(field, x0, length, i, F[i])` for each support point
/// i (none for the identity, whose F is I everywhere), length the bbox diagonal that scales F's error.
template <class Integrate>
std::vector<Eigen::Matrix3d> flow_gradients(const Problem& P, const RigidMotion& motion, const Positions& points,
                                            const std::vector<Region>& labels, int threads, Integrate&& integrate) {
  if (motion.is_identity()) return gradients(motion, points, labels, threads, [](int, Eigen::Matrix3d&) {});
  const DeformationField field = make_vfsd_field(P, motion);
  const double length = P.bbox_diagonal > 0.0 ? P.bbox_diagonal : 1.0;
  return gradients(motion, points, labels, threads, [&](int i, Eigen::Matrix3d& F) {
    integrate(field, Eigen::Vector3d(points.row(i).transpose()), length, i, F);
  });
}

}  // namespace

std::vector<Eigen::Matrix3d> deformation_gradients(const Problem& P, const RigidMotion& motion,
                                                   const Positions& points, const std::vector<Region>& labels,
                                                   int threads) {
  return flow_gradients(P, motion, points, labels, threads,
                        [&](const DeformationField& field, const Eigen::Vector3d& x0, double length, int,
                            Eigen::Matrix3d& F) { integrate_flow_gradient(field, P.integration, x0, length, F); });
}

std::vector<Eigen::Matrix3d> deformation_gradients_or_fail(const Problem& P, const RigidMotion& motion,
                                                           const Positions& points,
                                                           const std::vector<Region>& labels, int threads,
                                                           GradientFailures* failures) {
  VFSD_ASSERT(failures != nullptr);
  const int n = static_cast<int>(points.rows());
  std::vector<unsigned char> retried(static_cast<std::size_t>(n), 0), failed(static_cast<std::size_t>(n), 0);
  std::vector<std::string> reason(static_cast<std::size_t>(n));
  IntegratorSettings retry = P.integration;
  retry.h_min = P.integration.h_min * 1e-3;
  std::vector<Eigen::Matrix3d> F = flow_gradients(
      P, motion, points, labels, threads,
      [&](const DeformationField& field, const Eigen::Vector3d& x0, double length, int i, Eigen::Matrix3d& Fi) {
        try {
          integrate_flow_gradient(field, P.integration, x0, length, Fi);
          return;
        } catch (const IntegrationFailure&) {
          retried[i] = 1;
        }
        try {
          integrate_flow_gradient(field, retry, x0, length, Fi);
        } catch (const IntegrationFailure& e) {
          failed[i] = 1;
          reason[i] = e.what();
          Fi.setIdentity();
        }
      });
  failures->failed.assign(failed.begin(), failed.end());
  failures->retried = 0;
  failures->count = 0;
  failures->first_reason.clear();
  for (int i = 0; i < n; ++i) {
    failures->retried += retried[i];
    failures->count += failed[i];
    if (failed[i] && failures->first_reason.empty()) failures->first_reason = reason[i];
  }
  return F;
}

Positions transport_normals(const std::vector<Eigen::Matrix3d>& F, const Positions& rest_normals) {
  VFSD_ASSERT(static_cast<Eigen::Index>(F.size()) == rest_normals.rows());
  Positions out(rest_normals.rows(), 3);
  for (Eigen::Index v = 0; v < rest_normals.rows(); ++v) {
    const Eigen::Vector3d n = rest_normals.row(v).transpose();
    // F⁻ᵀ n = cof(F) n / det F; the cofactor needs no inverse and keeps the direction for any det > 0.
    const Eigen::Matrix3d& A = F[static_cast<std::size_t>(v)];
    Eigen::Matrix3d cof;
    cof.col(0) = A.col(1).cross(A.col(2));
    cof.col(1) = A.col(2).cross(A.col(0));
    cof.col(2) = A.col(0).cross(A.col(1));
    Eigen::Vector3d m = cof * n;
    if (A.determinant() < 0.0) m = -m;
    const double len = m.norm();
    if (len > 0.0) out.row(v) = (m / len).transpose();
    else out.row(v).setZero();
  }
  return out;
}

std::vector<double> normal_angles(const Positions& a, const Positions& b) {
  VFSD_ASSERT(a.rows() == b.rows());
  std::vector<double> out(static_cast<std::size_t>(a.rows()), 0.0);
  for (Eigen::Index v = 0; v < a.rows(); ++v) {
    const Eigen::Vector3d x = a.row(v).transpose(), y = b.row(v).transpose();
    if (x.squaredNorm() == 0.0 || y.squaredNorm() == 0.0) continue;
    out[static_cast<std::size_t>(v)] = std::atan2(x.cross(y).norm(), x.dot(y));  // accurate near 0 and π
  }
  return out;
}

JacobianNormals jacobian_normals(const Problem& P, double amount, int threads) {
  VFSD_CHECK(std::isfinite(amount), "jacobian normals: amount must be finite, got ", amount);
  Stopwatch watch;
  JacobianNormals out;
  out.gradients = deformation_gradients(P, P.motion.scaled(amount), P.rest.V, P.regions.labels, threads);
  out.normals = transport_normals(out.gradients, vertex_normals(P.rest.V, P.rest.F));
  out.ms = watch.elapsed_ms();
  return out;
}

}  // namespace vfsd
