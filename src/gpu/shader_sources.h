#pragma once
/// \file shader_sources.h
/// The compute shaders of src/gpu/shaders/, embedded at build time (src/gpu/CMakeLists.txt).

#include <string>
#include <vector>

namespace vfsd::gpu {

struct EmbeddedShader {
  const char* name;    ///< file name, e.g. "vfsd.comp"
  const char* source;  ///< the file's text (no #version line: the host prepends it)
};

/// Every embedded shader, in file-name order.
const std::vector<EmbeddedShader>& embedded_shaders();

/// The source of the shader file `name`. \throw std::logic_error if it was not embedded.
const char* shader_source(const std::string& name);

}  // namespace vfsd::gpu
