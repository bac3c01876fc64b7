#include "deform/integrator.h"

namespace vfsd {

void IntegratorSettings::validate() const {
  VFSD_CHECK(std::isfinite(atol) && atol > 0, "integration: atol must be > 0, got ", atol);
  VFSD_CHECK(rk4_steps >= 1, "integration: steps must be >= 1, got ", rk4_steps);
  VFSD_CHECK(std::isfinite(h_initial) && h_initial > 0, "integration: h_initial must be > 0, got ", h_initial);
  VFSD_CHECK(std::isfinite(h_max) && h_max > 0, "integration: h_max must be > 0, got ", h_max);
  VFSD_CHECK(std::isfinite(h_min) && h_min > 0 && h_min <= h_max, "integration: h_min must be in (0, h_max], got ",
             h_min);
  VFSD_CHECK(max_steps >= 1, "integration: max_steps must be >= 1, got ", max_steps);
}

std::string path_line_failure(PathLineFailure kind, const PathLineFailurePoint& at, const IntegratorSettings& s) {
  const std::string vertex = at.vertex >= 0 ? detail::concat(" for vertex ", at.vertex) : std::string();
  switch (kind) {
    case PathLineFailure::NonFinite:
      return detail::concat("DOPRI5: non-finite state at t = ", at.t, vertex, " (field singular? tubes touching?)");
    case PathLineFailure::StepBelowHmin:
      return detail::concat("DOPRI5: step ", at.step, " below h_min ", s.h_min, " at t = ", at.t, vertex, " (atol ",
                            s.atol, "): the field is too steep here (tubes nearly touching?), or atol is below what double "
                            "precision resolves at these coordinates (raise integration.tolerance)");
    case PathLineFailure::TooManySteps:
      return detail::concat("DOPRI5: more than ", s.max_steps, " steps before t = ", at.t_end, vertex,
                            " (stuck at t = ", at.t, ", atol ", s.atol, "; a looser integration.tolerance needs fewer steps)");
  }
  return detail::concat("DOPRI5: unknown failure ", static_cast<int>(kind), " at t = ", at.t, vertex);
}

}  // namespace vfsd
