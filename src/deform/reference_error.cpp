#include "deform/reference_error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/errors.h"
#include "deform/central_boundary.h"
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
  // With a central boundary (docs/method.md §4j) the reference integrates the world field u of the side the
  // vertex starts on (not the deformer's moving frame of stage A): the central band moves by C in closed form.
  const bool identity = problem.motion.scaled(amount).is_identity();
  std::optional<DeformationField> field;
  std::optional<CentralField> central;
  if (!identity && problem.central) central.emplace(make_central_field(problem, amount));
  else if (!identity) field.emplace(make_vfsd_field(problem, amount));
  const auto reference = [&](int v) -> Eigen::Vector3d {
    const Eigen::Vector3d x0 = problem.rest.V.row(v).transpose();
    if (central) {
      if (problem.central->inner_stage->regions.labels[v] == Region::OuterBand)
        return central->central_motion().apply(x0);
      const CentralSide side = central_side(*problem.central, v);
      return integrate_rk4([&](const Eigen::Vector3d& x, double t) { return central->velocity(x, t, side); }, x0, 0.0,
                           1.0, settings.rk4_steps);
    }
    if (!field) return x0;
    return integrate_rk4([&](const Eigen::Vector3d& x, double t) { return field->velocity(x, t); }, x0, 0.0, 1.0,
                         settings.rk4_steps);
  };
  out.max_relative = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, picked.size(), 4), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double worst) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const Eigen::Vector3d ref = reference(picked[i]);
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
