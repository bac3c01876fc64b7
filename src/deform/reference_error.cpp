#include "deform/reference_error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/errors.h"
#include "deform/integrator.h"
#include "deform/problem_field.h"

namespace vfsd {

ReferenceError vfsd_reference_error(const Problem& problem, double amount, const Positions& deformed,
                                    const ReferenceErrorSettings& settings) {
  VFSD_CHECK(std::isfinite(amount), "reference error: amount must be finite, got ", amount);
  VFSD_CHECK(settings.samples >= 0, "reference error: samples must be >= 0 (0 = all), got ", settings.samples);
  VFSD_CHECK(settings.rk4_steps > 0, "reference error: rk4_steps must be > 0, got ", settings.rk4_steps);
  VFSD_CHECK(deformed.rows() == problem.rest.num_vertices(), "reference error: ", deformed.rows(),
             " deformed vertices for a rest mesh of ", problem.rest.num_vertices());
  ReferenceError out;
  out.rk4_steps = settings.rk4_steps;
  const std::vector<int> support = problem.regions.vertices(Region::Support);
  if (support.empty()) return out;
  // Evenly spread over the support (all of it for samples = 0 or at least its size).
  const std::size_t n = support.size();
  const std::size_t m = settings.samples == 0 ? n : std::min(n, static_cast<std::size_t>(settings.samples));
  std::vector<int> picked(m);
  for (std::size_t i = 0; i < m; ++i) picked[i] = support[i * n / m];
  out.samples = static_cast<int>(picked.size());
  // The reference: the rest position for the identity, else the RK4 path line of the same field.
  std::optional<DeformationField> field;
  if (!problem.motion.scaled(amount).is_identity()) field.emplace(make_vfsd_field(problem, amount));
  const auto velocity = [&field](const Eigen::Vector3d& x, double t) { return field->velocity(x, t); };
  out.max_relative = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, picked.size(), 4), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double worst) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const Eigen::Vector3d x0 = problem.rest.V.row(picked[i]).transpose();
          const Eigen::Vector3d ref = field ? integrate_rk4(velocity, x0, 0.0, 1.0, settings.rk4_steps) : x0;
          const double dev = (ref - deformed.row(picked[i]).transpose()).norm();
          worst = std::isfinite(dev) ? std::max(worst, dev) : INFINITY;
        }
        return worst;
      },
      [](double a, double b) { return std::max(a, b); });
  const double diag = problem.bbox_diagonal > 0.0 ? problem.bbox_diagonal : 1.0;
  out.max_relative /= diag;
  VFSD_CHECK(std::isfinite(out.max_relative), "reference error: non-finite deviation (a NaN or infinite deformed position?)");
  return out;
}

}  // namespace vfsd
