#pragma once
/// \file gl_program.h
/// A compiled and linked compute program. Sources are assembled from a preamble (the #version line,
/// extensions and injected #defines) and the shader body, joined by `#line 1` so that the driver's
/// info log refers to the body's own line numbers.

#include <string>

#include "core/errors.h"
#include "gpu/gl_context.h"

namespace vfsd::gpu {

/// A compute shader failed to compile or the program failed to link. what() holds the stage, the
/// shader's name, the driver's info log (with its line numbers) and the quoted source lines it names.
class GlShaderError : public BackendUnavailable {
 public:
  GlShaderError(const std::string& what, std::string log) : BackendUnavailable(what), log_(std::move(log)) {}
  /// The raw GLSL info log.
  const std::string& log() const { return log_; }

 private:
  std::string log_;
};

class GlProgram {
 public:
  /// Compiles `preamble + "#line 1\n" + body` as a compute shader and links it.
  /// \param name names the shader in error messages (e.g. "vfsd.comp").
  /// \throw GlShaderError with the info log on a compile or link error.
  GlProgram(const GlFunctions& gl, const std::string& name, const std::string& preamble, const std::string& body);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  GLuint id() const { return program_; }
  /// The info log of a successful compile/link (warnings; often empty).
  const std::string& warnings() const { return warnings_; }
  /// Compile + link wall time in milliseconds.
  double build_ms() const { return build_ms_; }

 private:
  const GlFunctions& gl_;
  GLuint program_ = 0;
  std::string warnings_;
  double build_ms_ = 0.0;
};

/// The lines of `body` named in a GLSL info log ("0:12(3): error", "0(12) : error", "ERROR: 0:12:"),
/// each as "  12 | source text"; empty when the log names none.
std::string quote_log_lines(const std::string& log, const std::string& body);

}  // namespace vfsd::gpu
