#include "gpu/path_line_status.h"

#include "core/errors.h"

namespace vfsd::gpu {

std::optional<PathLineFailure> path_line_status_failure(unsigned status_word, int vertex) {
  switch (const unsigned status = status_word & 0xffu) {
    case kStatusOk:
      return std::nullopt;
    case kStatusNonFinite:
      return PathLineFailure::NonFinite;
    case kStatusHmin:
      return PathLineFailure::StepBelowHmin;
    case kStatusMaxSteps:
      return PathLineFailure::TooManySteps;
    default:
      VFSD_THROW(SolverFailure, "vfsd (glsl): unknown path-line status ", status, " at vertex ", vertex);
  }
}

std::string path_line_status_message(unsigned status_word, const PathLineFailurePoint& at,
                                     const IntegratorSettings& settings) {
  const std::optional<PathLineFailure> kind = path_line_status_failure(status_word, at.vertex);
  return kind ? path_line_failure(*kind, at, settings) : std::string();
}

}  // namespace vfsd::gpu
