#pragma once
// The failure message of one path line from the scalar integrator and from the lane driver, for the tests
// that hold every integrator to one wording (path_line_failure).
#include <limits>
#include <string>
#include <vector>

#include "deform/integrator.h"
#include "deform/lane_driver.h"
#include "field/deformation_field.h"
#include "field/field_kernel.h"

namespace vfsd::test {

// The three failures, provoked on the same vertex: a NaN start point, a tolerance no step meets with an
// h_min above the first shrunk step, and a step budget the first two (rejected) steps exceed.
enum class ProvokedFailure { NonFinite, StepBelowHmin, TooManySteps };

inline IntegratorSettings provoking_settings(IntegratorSettings s, ProvokedFailure f) {
  if (f == ProvokedFailure::StepBelowHmin) s.atol = 1e-14, s.h_min = 0.05;  // the first step (0.1) shrinks to 0.02
  if (f == ProvokedFailure::TooManySteps) s.atol = 1e-14, s.max_steps = 1;  // two rejections, still at t = 0
  return s;
}

inline Positions provoking_rest(Positions rest, ProvokedFailure f, int vertex) {
  if (f == ProvokedFailure::NonFinite) rest(vertex, 0) = std::numeric_limits<double>::quiet_NaN();
  return rest;
}

// What integrate_dopri5 throws for `vertex`'s path line ("no failure" if nothing).
inline std::string scalar_failure(const DeformationField& field, const IntegratorSettings& s, const Positions& rest,
                                  int vertex) {
  const auto v = [&field](const Eigen::Vector3d& x, double t) { return field.velocity(x, t); };
  try {
    integrate_dopri5(v, Eigen::Vector3d(rest.row(vertex).transpose()), 0.0, 1.0, s, nullptr, vertex);
  } catch (const IntegrationFailure& e) {
    return e.what();
  }
  return "no failure";
}

// What the lane driver throws for the path lines of `vertices` ("no failure" if nothing).
inline std::string lane_failure(const FieldKernel& kernel, const IntegratorSettings& s, const Positions& rest,
                                const std::vector<int>& vertices) {
  const int n = static_cast<int>(vertices.size());
  Positions out = rest;
  std::vector<PathStats> stats(n);
  std::vector<unsigned char> violation(n);
  try {
    integrate_path_lines(kernel, s, rest, vertices, 0, n, out, stats, violation);
  } catch (const IntegrationFailure& e) {
    return e.what();
  }
  return "no failure";
}

// Same for `vertex`'s path line alone.
inline std::string lane_failure(const FieldKernel& kernel, const IntegratorSettings& s, const Positions& rest,
                                int vertex) {
  return lane_failure(kernel, s, rest, std::vector<int>{vertex});
}

}  // namespace vfsd::test
