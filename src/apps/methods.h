#pragma once
/// \file methods.h
/// The method names of DESIGN.md and the factory that builds their deformers.

#include <memory>
#include <string>
#include <vector>

#include "deform/deformer.h"

namespace vfsd::app {

/// Options shared by all methods (each uses what applies to it).
struct MethodOptions {
  int threads = 0;            ///< worker threads (0 = all)
  std::string backend = "cpu";///< vfsd: "cpu" or "glsl"
  bool preflight = true;      ///< vfsd: refuse motions whose tubes touch
  std::string precision = "float";  ///< vfsd glsl backend: "float" or "double"
};

/// Every method name this build knows, in the order `vfsd compare` runs them.
std::vector<std::string> method_names();

/// Builds the deformer for `name` ("vfsd-glsl" is an alias of vfsd with backend glsl).
/// \throw InvalidInput listing the valid names for an unknown one.
std::unique_ptr<Deformer> make_deformer(const std::string& name, const MethodOptions& options);

}  // namespace vfsd::app
