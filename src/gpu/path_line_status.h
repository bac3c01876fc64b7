#pragma once
/// \file path_line_status.h
/// The per-path-line status word that shaders/vfsd.comp writes (out_stats.w: bits 0–7 the outcome, bit 8
/// the band violation at t = 1) and its decoding into the integrators' one failure wording
/// (path_line_failure, deform/integrator.h). Pure functions, no GL: tests decode without a context.

#include <optional>
#include <string>

#include "deform/integrator.h"

namespace vfsd::gpu {

/// The outcomes vfsd.comp writes (STATUS_* there).
inline constexpr unsigned kStatusOk = 0, kStatusNonFinite = 1, kStatusHmin = 2, kStatusMaxSteps = 3;

/// The failure a status word reports; nullopt for a path line that reached t = 1.
/// \throw SolverFailure naming `vertex` for an outcome the shader does not write.
std::optional<PathLineFailure> path_line_status_failure(unsigned status_word, int vertex);

/// path_line_failure's message for a status word, empty for a path line that reached t = 1.
/// \param at the time the shader reports (out_pos.w), the vertex, and for kStatusHmin the shrunk step
///        (out_pos.x). \throw as path_line_status_failure.
std::string path_line_status_message(unsigned status_word, const PathLineFailurePoint& at,
                                     const IntegratorSettings& settings);

/// Whether the path line ended inside a tube at t = 1.
inline bool path_line_band_violation(unsigned status_word) { return ((status_word >> 8) & 1u) != 0; }

}  // namespace vfsd::gpu
