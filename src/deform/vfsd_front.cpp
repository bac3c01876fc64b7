#include "deform/vfsd_front.h"

#include <algorithm>

#include "core/errors.h"
#include "core/timer.h"

namespace vfsd {

VfsdFront::VfsdFront(std::string who, bool preflight, bool compute_normals)
    : who_(std::move(who)), preflight_on_(preflight), compute_normals_(compute_normals) {}

void VfsdFront::prepare(std::shared_ptr<const Problem> problem) {
  VFSD_CHECK(problem != nullptr, who_, ": no problem given");
  problem_ = std::move(problem);
  support_ = problem_->regions.vertices(Region::Support);
  rigid_.clear();
  for (int v = 0; v < problem_->rest.num_vertices(); ++v)
    if (problem_->regions.is_rigid(v)) rigid_.push_back(v);
  const Boundaries& b = problem_->boundaries;
  if (preflight_on_) radii_ = tube_radii(b.inner, b.params.t_inner, b.outer, b.params.t_outer);
}

DeformResult VfsdFront::deform(double amount, const IntegrateSupport& integrate_support) {
  VFSD_ASSERT(problem_ != nullptr);
  const Problem& P = *problem_;
  DeformResult result;
  Stopwatch watch;
  result.positions = P.rest.V;  // O ∪ Fx (and everything, for the identity) stay bit-identical
  const RigidMotion motion = P.motion.scaled(amount);
  IntegrationStats stats;
  if (!motion.is_identity()) {
    if (preflight_on_) {
      preflight_ = preflight_tubes(P.boundaries.inner, P.boundaries.outer, radii_, motion);
      if (!preflight_.ok) VFSD_THROW(InvalidInput, "pre-flight (amount ", amount, "): ", preflight_.message);
    }
    for (int v : rigid_) result.positions.row(v) = motion.apply(P.rest.V.row(v).transpose()).transpose();
    stats = integrate(motion, result.positions, integrate_support);
  }
  result.integration = stats;
  result.deform_ms = watch.elapsed_ms();
  if (compute_normals_) {
    watch.restart();
    result.normals = vertex_normals(result.positions, P.rest.F);
    result.normals_ms = watch.elapsed_ms();
  }
  require_finite_result(result, who_);
  return result;
}

IntegrationStats VfsdFront::integrate(const RigidMotion& motion, Positions& positions,
                                      const IntegrateSupport& integrate_support) const {
  std::vector<PathStats> per_vertex(support_.size());
  std::vector<unsigned char> violation(support_.size(), 0);
  try {
    integrate_support({*problem_, motion, support_, positions, per_vertex, violation});
  } catch (const IntegrationFailure& e) {
    VFSD_THROW(SolverFailure, "vfsd: ", e.what());  // one wording for every backend (path_line_failure)
  }
  return reduce_path_stats(per_vertex, violation);
}

IntegrationStats reduce_path_stats(const std::vector<PathStats>& stats, const std::vector<unsigned char>& violation) {
  IntegrationStats out;
  const int ns = static_cast<int>(stats.size());
  long long accepted = 0;
  for (int i = 0; i < ns; ++i) {
    accepted += stats[i].accepted;
    out.steps_max = std::max(out.steps_max, stats[i].accepted);
    out.rejected += stats[i].rejected;
    out.evaluations += stats[i].evaluations;
    out.band_violations += violation[i];
  }
  out.steps_mean = ns > 0 ? static_cast<double>(accepted) / ns : 0.0;
  return out;
}

}  // namespace vfsd
