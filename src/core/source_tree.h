#pragma once
/// \file source_tree.h
/// Where tests and benchmarks find the repository's data files (experiments/scenarios, tests/data): the
/// folder named by $VFSD_SOURCE_DIR when it is set, else the source folder compiled in. A bundled binary
/// (scripts/gpu_bundle.sh) runs in another copy of the repository, whose path the build could not know.

#include <cstdlib>
#include <string>

namespace vfsd {

/// $VFSD_SOURCE_DIR if set and non-empty, else `compiled` (the build's VFSD_SOURCE_DIR).
inline std::string source_tree(const char* compiled) {
  const char* env = std::getenv("VFSD_SOURCE_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(compiled);
}

}  // namespace vfsd
