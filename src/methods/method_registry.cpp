#include "methods/method_registry.h"

#include <algorithm>

#include "core/errors.h"
#include "deform/refined_vfsd_deformer.h"
#include "deform/vfsd_deformer.h"
#include "metrics/fold_attribution.h"
#ifdef VFSD_HAVE_BASELINES
#include "baselines/cgal_arap.h"
#include "baselines/kelvinlet_deformer.h"
#include "baselines/lse_deformer.h"
#include "baselines/polyharmonic_deformer.h"
#include "baselines/rigid_handle_deformer.h"
#endif
#ifdef VFSD_HAVE_GPU
#include "gpu/glsl_deformer.h"
#endif

namespace vfsd {

namespace {

#ifdef VFSD_HAVE_GPU
constexpr bool kHaveGpu = true;
constexpr const char* kValidBackends = "cpu, glsl";
#else
constexpr bool kHaveGpu = false;
constexpr const char* kValidBackends = "cpu";
#endif

/// VFSD on `backend`; `name` is the method name the user gave (the error names it).
std::unique_ptr<Deformer> make_vfsd(const std::string& name, const std::string& backend, const MethodOptions& o) {
  if (backend == "cpu")
    return std::make_unique<VfsdDeformer>(VfsdSettings{.threads = o.threads, .preflight = o.preflight});
#ifdef VFSD_HAVE_GPU
  if (backend == "glsl") return make_glsl_deformer(o.preflight, o.precision);
#endif
  VFSD_THROW(InvalidInput, "method '", name, "': backend '", backend, "' is not available in this build (valid: ",
             kValidBackends, ")");
}

/// The factory of a method that takes no MethodOptions field: a deformer of type D with fixed settings.
template <class D, class Settings>
MethodInfo::Factory with_settings(Settings settings) {
  return [settings](const MethodOptions&) -> std::unique_ptr<Deformer> { return std::make_unique<D>(settings); };
}

#ifdef VFSD_HAVE_BASELINES
/// kelvinlet / kelvinlet-brush: threads and steps (0 = the settings' default) from the options.
MethodInfo::Factory make_kelvinlet(KelvinletMode mode) {
  return [mode](const MethodOptions& o) -> std::unique_ptr<Deformer> {
    KelvinletSettings s{.mode = mode, .threads = o.threads};
    if (o.steps != 0) s.steps = o.steps;
    return std::make_unique<KelvinletDeformer>(s);
  };
}
#endif

std::vector<MethodInfo> build_registry() {
  using enum MethodKind;
  // One entry per method, in `vfsd compare` order. A new method: its header and source, its test, one entry.
  std::vector<MethodInfo> r = {
      {"vfsd", {}, SpaceDeformation,
       "implicit-boundary VFSD: support vertices follow path lines of the blended divergence-free field",
       {"threads", "backend", "preflight", "precision"},
       [](const MethodOptions& o) { return make_vfsd("vfsd", o.backend, o); }},
      // Listed only when built with the GPU module, but always known, so its error names the backend.
      {"vfsd-glsl", {}, SpaceDeformation, "vfsd with the path lines integrated by a GLSL compute shader",
       {"preflight", "precision"}, [](const MethodOptions& o) { return make_vfsd("vfsd-glsl", "glsl", o); },
       kHaveGpu},
      {"vfsd-refined", {}, SpaceDeformation,
       "vfsd on the mesh refined where its chords depart from the flow (flow-adaptive refinement at λ = 1)",
       {"threads", "backend", "preflight", "precision", "refine"},
       [](const MethodOptions& o) -> std::unique_ptr<Deformer> {
         return std::make_unique<RefinedVfsdDeformer>(make_vfsd("vfsd-refined", o.backend, o), o.refine,
                                                      VfsdSettings{.threads = o.threads, .preflight = o.preflight},
                                                      refinable_fold_faces);
       }},
  };
#ifdef VFSD_HAVE_BASELINES
  const std::vector<MethodInfo> baselines = {
      {polyharmonic_method_name(1), {"harmonic"}, SurfaceSolve,
       "Δd = 0 on the support, cotangent Laplacian (Botsch & Kobbelt 2004)", {},
       with_settings<PolyharmonicDeformer>(PolyharmonicSettings{.order = 1})},
      {polyharmonic_method_name(2), {"biharmonic"}, SurfaceSolve,
       "Δ²d = 0 on the support, cotangent Laplacian (Botsch & Kobbelt 2004)", {},
       with_settings<PolyharmonicDeformer>(PolyharmonicSettings{.order = 2})},
      {polyharmonic_method_name(3), {"triharmonic"}, SurfaceSolve,
       "Δ³d = 0 on the support, cotangent Laplacian (Botsch & Kobbelt 2004)", {},
       with_settings<PolyharmonicDeformer>(PolyharmonicSettings{.order = 3})},
      {"lse", {}, SurfaceSolve, "Laplacian surface editing with linearised similarities (Sorkine et al. 2004)", {},
       with_settings<LseDeformer>(LseSettings{})},
      {arap_method_name(ArapVariant::Original), {}, SurfaceSolve,
       "as-rigid-as-possible, CGAL ORIGINAL_ARAP (Sorkine & Alexa 2007)", {},
       with_settings<CgalArapDeformer>(ArapSettings{.variant = ArapVariant::Original})},
      {arap_method_name(ArapVariant::SmoothRotationEnhanced), {}, SurfaceSolve,
       "smooth-rotation-enhanced ARAP, CGAL SRE_ARAP (Levi & Gotsman 2014)", {},
       with_settings<CgalArapDeformer>(ArapSettings{.variant = ArapVariant::SmoothRotationEnhanced})},
      {arap_method_name(ArapVariant::SpokesAndRims), {}, SurfaceSolve,
       "ARAP with the spokes-and-rims energy, CGAL SPOKES_AND_RIMS (Chao et al. 2010)", {},
       with_settings<CgalArapDeformer>(ArapSettings{.variant = ArapVariant::SpokesAndRims})},
      // A map of all of space, but SurfaceSolve: SpaceDeformation's metrics sample VFSD's own flow
      // (reference_error, the space-map field distortion), which would not be this method's map.
      {"kelvinlet", {"kelvinlets"}, SurfaceSolve,
       "regularized Kelvinlets (de Goes & James 2017), nu = 0.5, at the boundary polygons' points, forces "
       "solved per small step so both boundaries are met",
       {"threads", "steps"}, make_kelvinlet(KelvinletMode::Anchored)},
      {"kelvinlet-brush", {}, SurfaceSolve,
       "one regularized Kelvinlet grab + twist brush (nu = 0.5, bi-scale) at the inner polygon, in small steps",
       {"threads", "steps"}, make_kelvinlet(KelvinletMode::Brush)},
      {"rigid-handle", {}, SurfaceSolve, "the floor: H ∪ I move rigidly, every other vertex stays at rest", {},
       with_settings<RigidHandleDeformer>(RigidHandleSettings{})},
  };
  r.insert(r.end(), baselines.begin(), baselines.end());
#endif
  return r;
}

[[noreturn]] void throw_unknown_method(const std::string& name) {
  std::string valid;
  for (const auto& m : method_names()) valid += (valid.empty() ? "" : ", ") + m;
  VFSD_THROW(InvalidInput, "unknown method '", name, "' (valid: ", valid, ")");
}

const MethodInfo& known_method(const std::string& name) {
  const MethodInfo* info = find_method(name);
  if (info == nullptr) throw_unknown_method(name);
  return *info;
}

}  // namespace

const char* method_kind_name(MethodKind kind) {
  switch (kind) {
    case MethodKind::SpaceDeformation: return "space_deformation";
    case MethodKind::SurfaceSolve: return "surface_solve";
  }
  VFSD_THROW(InvalidInput, "method kind ", static_cast<int>(kind), " is not a MethodKind");
}

const std::vector<std::string>& method_option_names() {
  static const std::vector<std::string> names = {"threads", "backend", "preflight", "precision", "steps", "refine"};
  return names;
}

const std::vector<MethodInfo>& method_registry() {
  static const std::vector<MethodInfo> registry = build_registry();
  return registry;
}

const MethodInfo* find_method(const std::string& name_or_alias) {
  for (const MethodInfo& m : method_registry())
    if (m.name == name_or_alias || std::ranges::find(m.aliases, name_or_alias) != m.aliases.end()) return &m;
  return nullptr;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const MethodInfo& m : method_registry())
    if (m.available) names.push_back(m.name);
  return names;
}

std::unique_ptr<Deformer> make_deformer(const std::string& name, const MethodOptions& options) {
  return known_method(name).make(options);
}

MethodKind method_kind(const std::string& method) { return known_method(method).kind; }

bool is_space_deformation(const std::string& method) { return method_kind(method) == MethodKind::SpaceDeformation; }

}  // namespace vfsd
