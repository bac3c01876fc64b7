#include <stdexcept>

#include "gpu/shader_sources.h"

namespace vfsd::gpu {

const char* shader_source(const std::string& name) {
  for (const auto& s : embedded_shaders())
    if (name == s.name) return s.source;
  std::string known;
  for (const auto& s : embedded_shaders()) known += std::string(known.empty() ? "" : ", ") + s.name;
  throw std::logic_error("internal error: shader '" + name + "' is not embedded (embedded: " + known + ")");
}

}  // namespace vfsd::gpu
