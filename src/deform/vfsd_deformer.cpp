#include "deform/vfsd_deformer.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <optional>

#include "core/errors.h"
#include "core/progress.h"
#include "core/timer.h"
#include "deform/lane_driver.h"
#include "deform/problem_field.h"
#include "field/deformation_field.h"
#include "field/field_kernel.h"

namespace vfsd {

VfsdDeformer::VfsdDeformer(VfsdSettings settings)
    : settings_(settings), front_("vfsd", settings.preflight, settings.compute_normals, /*central_supported=*/true, settings.threads) {
  VFSD_CHECK(settings_.threads >= 0, "vfsd: threads must be >= 0, got ", settings_.threads);
}

void VfsdDeformer::prepare(std::shared_ptr<const Problem> problem) {
  Stopwatch watch;
  front_.prepare(std::move(problem));
  setup_ms_ = watch.elapsed_ms();
}

std::vector<std::pair<std::string, std::string>> VfsdDeformer::backend_info() const {
  auto info = front_.central_info();
  if (!kernel_code_.empty()) info.insert(info.begin(), std::make_pair(std::string("kernel"), kernel_code_));
  return info;
}

DeformResult VfsdDeformer::deform(double amount) {
  require_deformable(front_.prepared(), amount);
  kernel_code_.clear();  // no kernel runs for the identity
  return front_.deform(amount, [this](const SupportPathLines& lines) { integrate_support(lines); });
}

void VfsdDeformer::integrate_support(const SupportPathLines& lines) {
  kernel_code_ = integrate_vfsd_path_lines(lines.problem, lines.motion, lines.problem.rest.V, lines.support,
                                           lines.positions, lines.stats, lines.violation, settings_);
}

std::string integrate_vfsd_path_lines(const Problem& P, const RigidMotion& motion, const Positions& starts,
                                      const std::vector<int>& rows, Positions& out, std::vector<PathStats>& stats,
                                      std::vector<unsigned char>& violation, const VfsdSettings& settings) {
  VFSD_ASSERT(stats.size() == rows.size() && violation.size() == rows.size());
  const DeformationField field = make_vfsd_field(P, motion);
  const auto velocity = [&field](const Eigen::Vector3d& x, double t) { return field.velocity(x, t); };
  const IntegratorSettings& is = P.integration;
  const std::vector<int>& support = rows;
  const bool batched = settings.vectorized && is.method == Integrator::Dopri5 && FieldKernel::supports(field);
  std::optional<FieldKernel> kernel;
  if (batched)
    kernel.emplace(field, tolerance_below_float_reach(P) && settings.kernel == KernelPath::Fastest ? KernelPath::Double
                                                                                                  : settings.kernel);
  std::string code = batched ? kernel->code_name() : "scalar";
  auto work = [&](const tbb::blocked_range<int>& range) {
    if (batched) {
      integrate_path_lines(*kernel, is, starts, support, range.begin(), range.end(), out, stats, violation);
      progress_advance(range.size());
      return;
    }
    for (int i = range.begin(); i != range.end(); ++i) {
      const int v = support[i];
      const Eigen::Vector3d x0 = starts.row(v).transpose();
      const Eigen::Vector3d x1 = is.method == Integrator::Rk4
                                     ? integrate_rk4(velocity, x0, 0.0, 1.0, is.rk4_steps, &stats[i])
                                     : integrate_dopri5(velocity, x0, 0.0, 1.0, is, &stats[i], v);
      out.row(v) = x1.transpose();
      const FieldState end = field.evaluate(x1, 1.0);
      violation[i] = end.delta_inner <= 0.0 || end.delta_outer <= 0.0;
    }
    progress_advance(range.size());
  };
  // Ranges of about 1/8 of each thread's share: each range ends with its lanes draining (fewer path lines
  // left than lanes), so few large ranges waste fewer lane steps than many small ones, while 8 per thread
  // still balance the load (grain 64 before: the Table 1 box 6.42 → 6.20 ms, docs/method.md §4h).
  const int threads = settings.threads > 0 ? settings.threads : tbb::this_task_arena::max_concurrency();
  const int grain = std::clamp(static_cast<int>(support.size()) / (8 * std::max(1, threads)), 64, 4096);
  const tbb::blocked_range<int> all(0, static_cast<int>(support.size()), grain);
  const ProgressPhase phase("path lines", static_cast<std::int64_t>(support.size()));  // a terminal's line (core/progress.h)
  if (settings.threads > 0) {
    tbb::task_arena arena(settings.threads);
    arena.execute([&] { tbb::parallel_for(all, work); });
  } else {
    tbb::parallel_for(all, work);
  }
  return code;
}

}  // namespace vfsd
