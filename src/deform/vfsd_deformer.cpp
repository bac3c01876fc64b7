#include "deform/vfsd_deformer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <optional>

#include "core/errors.h"
#include "core/timer.h"
#include "deform/lane_driver.h"
#include "deform/problem_field.h"
#include "field/deformation_field.h"
#include "field/field_kernel.h"

namespace vfsd {

VfsdDeformer::VfsdDeformer(VfsdSettings settings) : settings_(settings) {
  VFSD_CHECK(settings_.threads >= 0, "vfsd: threads must be >= 0, got ", settings_.threads);
}

void VfsdDeformer::prepare(std::shared_ptr<const Problem> problem) {
  Stopwatch watch;
  VFSD_CHECK(problem != nullptr, "vfsd: no problem given");
  problem_ = std::move(problem);
  support_ = problem_->regions.vertices(Region::Support);
  rigid_.clear();
  for (int v = 0; v < problem_->rest.num_vertices(); ++v)
    if (problem_->regions.is_rigid(v)) rigid_.push_back(v);
  const Boundaries& b = problem_->boundaries;
  if (settings_.preflight) radii_ = tube_radii(b.inner, b.params.t_inner, b.outer, b.params.t_outer);
  setup_ms_ = watch.elapsed_ms();
}

std::vector<std::pair<std::string, std::string>> VfsdDeformer::backend_info() const {
  if (kernel_code_.empty()) return {};
  return {{"kernel", kernel_code_}};
}

DeformResult VfsdDeformer::deform(double amount) {
  require_deformable(problem_ != nullptr, amount);
  const Problem& P = *problem_;
  DeformResult result;
  Stopwatch watch;
  result.positions = P.rest.V;  // O ∪ Fx (and everything, for the identity) stay bit-identical
  kernel_code_.clear();          // no kernel runs for the identity
  const RigidMotion motion = P.motion.scaled(amount);
  IntegrationStats stats;
  if (!motion.is_identity()) {
    if (settings_.preflight) {
      preflight_ = preflight_tubes(P.boundaries.inner, P.boundaries.outer, radii_, motion);
      if (!preflight_.ok) VFSD_THROW(InvalidInput, "pre-flight (amount ", amount, "): ", preflight_.message);
    }
    for (int v : rigid_) result.positions.row(v) = motion.apply(P.rest.V.row(v).transpose()).transpose();

    const DeformationField field = make_vfsd_field(P, amount);
    const auto velocity = [&field](const Eigen::Vector3d& x, double t) { return field.velocity(x, t); };
    const IntegratorSettings& is = P.integration;
    const int ns = static_cast<int>(support_.size());
    std::vector<PathStats> per_vertex(ns);
    std::vector<unsigned char> violation(ns, 0);
    const bool batched = settings_.vectorized && is.method == Integrator::Dopri5 && FieldKernel::supports(field);
    std::optional<FieldKernel> kernel;
    if (batched) kernel.emplace(field, settings_.kernel);
    kernel_code_ = batched ? kernel_code_name(kernel->code()) : "scalar";
    auto work = [&](const tbb::blocked_range<int>& range) {
      if (batched) {
        integrate_path_lines(*kernel, is, P.rest.V, support_, range.begin(), range.end(), result.positions, per_vertex,
                             violation);
        return;
      }
      for (int i = range.begin(); i != range.end(); ++i) {
        const int v = support_[i];
        const Eigen::Vector3d x0 = P.rest.V.row(v).transpose();
        const Eigen::Vector3d x1 = is.method == Integrator::Rk4
                                       ? integrate_rk4(velocity, x0, 0.0, 1.0, is.rk4_steps, &per_vertex[i])
                                       : integrate_dopri5(velocity, x0, 0.0, 1.0, is, &per_vertex[i]);
        result.positions.row(v) = x1.transpose();
        const FieldState end = field.evaluate(x1, 1.0);
        violation[i] = end.delta_inner <= 0.0 || end.delta_outer <= 0.0;
      }
    };
    try {
      if (settings_.threads > 0) {
        tbb::task_arena arena(settings_.threads);
        arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, ns, 64), work); });
      } else {
        tbb::parallel_for(tbb::blocked_range<int>(0, ns, 64), work);
      }
    } catch (const IntegrationFailure& e) {
      VFSD_THROW(SolverFailure, "vfsd: ", e.what());
    }
    long long accepted = 0;
    for (int i = 0; i < ns; ++i) {
      accepted += per_vertex[i].accepted;
      stats.steps_max = std::max(stats.steps_max, per_vertex[i].accepted);
      stats.rejected += per_vertex[i].rejected;
      stats.evaluations += per_vertex[i].evaluations;
      stats.band_violations += violation[i];
    }
    stats.steps_mean = ns > 0 ? static_cast<double>(accepted) / ns : 0.0;
  }
  result.integration = stats;
  result.deform_ms = watch.elapsed_ms();
  if (settings_.compute_normals) {
    watch.restart();
    result.normals = vertex_normals(result.positions, P.rest.F);
    result.normals_ms = watch.elapsed_ms();
  }
  require_finite_result(result, method());
  return result;
}

}  // namespace vfsd
