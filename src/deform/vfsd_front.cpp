#include "deform/vfsd_front.h"

#include <algorithm>

#include "core/errors.h"
#include "core/timer.h"
#include "deform/central_boundary.h"

namespace vfsd {

VfsdFront::VfsdFront(std::string who, bool preflight, bool compute_normals, bool central_supported,
                     int normals_threads)
    : who_(std::move(who)),
      preflight_on_(preflight),
      compute_normals_(compute_normals),
      central_supported_(central_supported),
      normals_threads_(normals_threads) {}

void VfsdFront::prepare(std::shared_ptr<const Problem> problem) {
  VFSD_CHECK(problem != nullptr, who_, ": no problem given");
  problem_ = std::move(problem);
  support_ = problem_->regions.vertices(Region::Support);
  rigid_.clear();
  for (int v = 0; v < problem_->rest.num_vertices(); ++v)
    if (problem_->regions.is_rigid(v)) rigid_.push_back(v);
  normals_plan_.reset();
  rest_normals_.resize(0, 3);
  if (compute_normals_) {
    // A normal changes only where a face changes shape: around the support, and where a face joins H ∪ I
    // (moving by T_λ) to O ∪ Fx (at rest), which the regions allow; elsewhere it is the rest normal, rotated
    // on H ∪ I (docs/method.md §4i).
    const Mesh& rest = problem_->rest;
    std::vector<int> group(static_cast<std::size_t>(rest.num_vertices()), 0);  // O ∪ Fx
    for (int v : support_) group[v] = -1;
    for (int v : rigid_) group[v] = 1;
    normals_plan_.emplace(rest.F, group);
    rest_normals_ = vertex_normals(rest.V, rest.F, normals_threads_);
  }
  const Boundaries& b = problem_->boundaries;
  if (problem_->central) {
    const CentralStages& c = *problem_->central;
    VFSD_CHECK(central_supported_, who_, ": a central boundary (docs/method.md §4j) is not supported by this "
               "backend; use method vfsd (the CPU backend)");
    const auto same = [&](const Problem& s) {
      return s.rest.V.rows() == problem_->rest.V.rows() && s.rest.V == problem_->rest.V;
    };
    VFSD_CHECK(same(*c.inner_stage) && same(*c.outer_stage), who_,
               ": the central boundary's stages were built on another mesh (", c.inner_stage->rest.num_vertices(),
               " vertices for ", problem_->rest.num_vertices(), ")");
    return;  // the stages carry their own radii
  }
  if (preflight_on_) radii_ = tube_radii(b.inner, b.params.t_inner, b.outer, b.params.t_outer);
}

std::vector<std::pair<std::string, std::string>> VfsdFront::central_info() const {
  if (!problem_ || !problem_->central) return {};
  const CentralStages& c = *problem_->central;
  return {{"central_boundary", c.boundary.placement},
          {"central_fraction", detail::concat(c.fraction, c.fraction_chosen ? " (chosen)" : " (given)")}};
}

IntegrationStats VfsdFront::integrate_central(double amount, Positions& positions, const IntegrateSupport& integrate) {
  const Problem& P = *problem_;
  const CentralStages& c = *P.central;
  if (preflight_on_) {
    const CentralPreflight pf = preflight_central(c, P.motion, amount);
    const auto margin = [](const PreflightReport& r) { return r.min_gap - r.inner_radius - r.outer_radius; };
    preflight_ = margin(pf.inner_stage) <= margin(pf.outer_stage) ? pf.inner_stage : pf.outer_stage;
    if (!pf.ok) VFSD_THROW(InvalidInput, "pre-flight (amount ", amount, ", central boundary): ", pf.message);
  }
  const RigidMotion a = central_stage_inner_motion(P, amount), cm = central_motion(P, amount);
  cm.apply_rows(c.central_band, P.rest.V, positions);
  // Stage A: the paper's flow of A with the central polygon at rest, then carried by C (docs/method.md §4j).
  const std::vector<int> s1 = c.inner_stage->regions.vertices(Region::Support);
  const std::vector<int> s2 = c.outer_stage->regions.vertices(Region::Support);
  std::vector<PathStats> stats(s1.size() + s2.size());
  std::vector<unsigned char> violation(stats.size(), 0);
  std::vector<PathStats> st1(s1.size()), st2(s2.size());
  std::vector<unsigned char> vi1(s1.size(), 0), vi2(s2.size(), 0);
  try {
    integrate({*c.inner_stage, a, s1, positions, st1, vi1});
    cm.apply_rows(s1, positions, positions);
    integrate({*c.outer_stage, cm, s2, positions, st2, vi2});
  } catch (const IntegrationFailure& e) {
    VFSD_THROW(SolverFailure, "vfsd: ", e.what());
  }
  // Reduced in vertex order over S₁ ∪ S₂ (disjoint), independent of the thread count.
  std::size_t i1 = 0, i2 = 0;
  for (std::size_t k = 0; k < stats.size(); ++k) {
    const bool first = i2 >= s2.size() || (i1 < s1.size() && s1[i1] < s2[i2]);
    stats[k] = first ? st1[i1] : st2[i2];
    violation[k] = first ? vi1[i1++] : vi2[i2++];
  }
  return reduce_path_stats(stats, violation);
}

DeformResult VfsdFront::deform(double amount, const IntegrateSupport& integrate_support) {
  VFSD_ASSERT(problem_ != nullptr);
  const Problem& P = *problem_;
  DeformResult result;
  Stopwatch watch;
  result.positions = P.rest.V;  // O ∪ Fx (and everything, for the identity) stay bit-identical
  const RigidMotion motion = P.motion.scaled(amount);
  IntegrationStats stats;
  if (!motion.is_identity() && P.central) {
    motion.apply_rows(rigid_, P.rest.V, result.positions);
    stats = integrate_central(amount, result.positions, integrate_support);
  } else if (!motion.is_identity()) {
    if (preflight_on_) {
      preflight_ = preflight_tubes(P.boundaries.inner, P.boundaries.outer, radii_, motion);
      if (!preflight_.ok)
        VFSD_THROW(InvalidInput, "pre-flight (amount ", amount, "): ", preflight_.message,
                   central_supported_ ? "; or split the motion with a central boundary (scenario key "
                                        "boundaries.central, or vfsd deform --central auto; docs/method.md §4j)"
                                      : "");
    }
    motion.apply_rows(rigid_, P.rest.V, result.positions);
    stats = integrate(motion, result.positions, integrate_support);
  }
  result.integration = stats;
  result.deform_ms = watch.elapsed_ms();
  if (compute_normals_) {
    watch.restart();
    result.normals = rest_normals_;  // O ∪ Fx: their one-rings are at rest
    if (motion.kind == RigidMotion::Kind::Rotation) {
      const Eigen::Matrix3d R = motion.rotation_at(1.0);
      for (int v : rigid_) result.normals.row(v) = (R * result.normals.row(v).transpose()).transpose();
    }
    normals_plan_->compute(result.positions, P.rest.F, result.normals, normals_threads_);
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
