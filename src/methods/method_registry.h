#pragma once
/// \file method_registry.h
/// Every deformation method this build knows, in one table: its name (docs/design.md "Command-line
/// tool"), aliases, kind, a one-line summary, the MethodOptions fields that apply to it and how to build
/// its Deformer.
/// The tool, the experiments, the benches and the tests all build methods here, so a method is added
/// in one place (its own source and test, plus one entry in method_registry.cpp) and code that needs to
/// know what a method is asks its kind instead of matching its name.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deform/deformer.h"

namespace vfsd {

/// What a method computes, which decides what can be asked of its result.
enum class MethodKind {
  SpaceDeformation,  ///< a map of all of space (VFSD): the field distortion can use the map itself
  SurfaceSolve,      ///< positions of the surface vertices only (the boundary-constraint baselines)
};

/// "space_deformation" or "surface_solve" (the report and CSV spelling, like region_name()).
const char* method_kind_name(MethodKind kind);

/// Options shared by all methods; each uses the fields its MethodInfo::options names and ignores the rest.
struct MethodOptions {
  int threads = 0;                  ///< worker threads (0 = all hardware threads). Default 0.
  std::string backend = "cpu";      ///< vfsd: "cpu" or "glsl" (when built with the GPU module). Default "cpu".
  bool preflight = true;            ///< vfsd: refuse motions during which the tubes touch. Default true.
  std::string precision = "float";  ///< vfsd glsl backend: "float" or "double" (needs fp64). Default "float".
  int steps = 0;                    ///< kelvinlet: sub-steps per unit amount (0 = the method's default, 32).
  /// vfsd-refined: the refinement settings (deform/refine_settings.h); std::nullopt (default): the
  /// scenario's "refine" block, else the RefineSettings defaults (ε = 1e-3).
  std::optional<RefineSettings> refine;
};

/// The names of the MethodOptions fields, as MethodInfo::options spells them:
/// {"threads", "backend", "preflight", "precision", "steps", "refine"}.
const std::vector<std::string>& method_option_names();

/// One registered method.
struct MethodInfo {
  using Factory = std::function<std::unique_ptr<Deformer>(const MethodOptions&)>;

  std::string name;                  ///< the name method_names() lists and `--method` takes
  std::vector<std::string> aliases;  ///< further names find_method() and make_deformer() accept (not listed)
  MethodKind kind = MethodKind::SurfaceSolve;
  std::string summary;               ///< one line for help texts and the docs
  std::vector<std::string> options;  ///< the MethodOptions fields that apply (names of method_option_names())
  /// Builds a fresh deformer. \throw InvalidInput for options the method cannot honour (e.g. a backend
  /// this build lacks); BackendUnavailable when the backend exists but cannot start here (no GL context).
  Factory make;
  /// False when this build lacks the method's backend: method_names() leaves it out, and make() throws
  /// the backend error (so the message says what is missing instead of calling the name unknown).
  bool available = true;
};

/// Every method, in the order `vfsd compare` runs them: vfsd, vfsd-glsl, the baselines, rigid-handle.
/// Built once (thread-safe); the entries never change.
const std::vector<MethodInfo>& method_registry();

/// The entry whose name or one of whose aliases is `name_or_alias`, or nullptr.
const MethodInfo* find_method(const std::string& name_or_alias);

/// The names of the available methods, in registry order (`vfsd compare`'s default).
std::vector<std::string> method_names();

/// Builds the deformer for a name or alias ("vfsd-glsl" is vfsd with backend glsl).
/// \throw InvalidInput listing the valid names for an unknown one, or naming the backend for vfsd with a
///        backend this build lacks; BackendUnavailable when the GL context cannot be created.
std::unique_ptr<Deformer> make_deformer(const std::string& name, const MethodOptions& options);

/// The kind of a method, by the name Deformer::method() reports ("vfsd" for both backends) or any
/// registered name or alias. \throw InvalidInput listing the valid names for an unknown one.
MethodKind method_kind(const std::string& method);

/// method_kind(method) == MethodKind::SpaceDeformation. \throw as method_kind().
bool is_space_deformation(const std::string& method);

}  // namespace vfsd
