#pragma once
// GL-context guard shared by the GLSL tests: they skip cleanly where no context can be created
// (docs/design.md, the GLSL backend: OSMesa/llvmpipe here, EGL on real GPUs).
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "gpu/gl_context.h"

namespace vfsd::test {

/// Why no context can be created ("" when one can); probed once per process.
inline const std::string& gl_unavailable() {
  static const std::string why = [] {
    try {
      gpu::make_gl_context("");
      return std::string();
    } catch (const BackendUnavailable& e) {
      return std::string(e.what());
    }
  }();
  return why;
}

/// True where `e` says the GL lacks fp64: precision "double" is then unavailable, and a test of it skips
/// rather than fails.
inline bool lacks_fp64(const BackendUnavailable& e) { return std::string(e.what()).find("fp64") != std::string::npos; }

}  // namespace vfsd::test

/// Skips the current test when no GL context can be created, naming why.
#define REQUIRE_GL()                                                                                  \
  do {                                                                                                \
    if (!::vfsd::test::gl_unavailable().empty())                                                      \
      GTEST_SKIP() << "no GL context: " << ::vfsd::test::gl_unavailable();                            \
  } while (false)
