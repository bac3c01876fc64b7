#include "apps/methods.h"

#include "core/errors.h"
#include "deform/vfsd_deformer.h"
#ifdef VFSD_HAVE_BASELINES
#include "baselines/baseline_factory.h"
#endif
#ifdef VFSD_HAVE_GPU
#include "gpu/glsl_deformer.h"
#endif

namespace vfsd::app {

std::vector<std::string> method_names() {
  std::vector<std::string> names = {"vfsd"};
#ifdef VFSD_HAVE_GPU
  names.push_back("vfsd-glsl");
#endif
#ifdef VFSD_HAVE_BASELINES
  for (const auto& n : baseline_method_names()) names.push_back(n);
#endif
  return names;
}

std::unique_ptr<Deformer> make_deformer(const std::string& name, const MethodOptions& options) {
  if (name == "vfsd" || name == "vfsd-glsl") {
    const std::string backend = name == "vfsd-glsl" ? "glsl" : options.backend;
    if (backend == "cpu")
      return std::make_unique<VfsdDeformer>(VfsdSettings{.threads = options.threads, .preflight = options.preflight});
#ifdef VFSD_HAVE_GPU
    if (backend == "glsl") return make_glsl_deformer(options.preflight, options.precision);
#endif
#ifdef VFSD_HAVE_GPU
    const char* valid_backends = "cpu, glsl";
#else
    const char* valid_backends = "cpu";
#endif
    VFSD_THROW(InvalidInput, "method '", name, "': backend '", backend, "' is not available in this build (valid: ",
               valid_backends, ")");
  }
#ifdef VFSD_HAVE_BASELINES
  if (auto d = make_baseline_deformer(name, options.threads)) return d;
#endif
  std::string valid;
  for (const auto& m : method_names()) valid += (valid.empty() ? "" : ", ") + m;
  VFSD_THROW(InvalidInput, "unknown method '", name, "' (valid: ", valid, ")");
}

}  // namespace vfsd::app
