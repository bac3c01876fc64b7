// EGL provider. Display choice, in order:
//   1. the EGL device platform (EGL_EXT_device_enumeration + EGL_EXT_platform_device) on an NVIDIA
//      device (EGL_NV_device_cuda) or else the first hardware device (not EGL_MESA_device_software);
//   2. Mesa's surfaceless platform (EGL_MESA_platform_surfaceless);
//   3. any remaining device (Mesa's software device).
// VFSD_EGL_PLATFORM=device|surfaceless restricts the choice. The context is made current without a
// surface (EGL_KHR_surfaceless_context). The display is never terminated: eglTerminate would destroy
// the contexts of every other user of the same display in the process.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/errors.h"
#include "gpu/gl_context.h"

namespace vfsd::gpu::detail {
namespace {

void* egl_proc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

bool has_token(const char* list, const char* token) {
  if (!list) return false;
  const size_t n = std::strlen(token);
  for (const char* p = list; (p = std::strstr(p, token)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error 0x" + std::to_string(e);
  }
}

struct Candidate {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string description;
};

class EglContext final : public GlContext {
 public:
  EglContext() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client) VFSD_THROW(BackendUnavailable, "egl: no client extensions (EGL 1.5 / libglvnd missing?)");
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) VFSD_THROW(BackendUnavailable, "egl: eglGetPlatformDisplayEXT is missing");
    const char* force_env = std::getenv("VFSD_EGL_PLATFORM");
    const std::string force = force_env ? force_env : "";
    if (!force.empty() && force != "device" && force != "surfaceless")
      VFSD_THROW(InvalidInput, "VFSD_EGL_PLATFORM='", force, "' (valid: device, surfaceless)");

    std::vector<Candidate> preferred, fallback;
    if ((force.empty() || force == "device") && has_token(client, "EGL_EXT_device_enumeration") &&
        has_token(client, "EGL_EXT_platform_device")) {
      auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      auto query_string =
          reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
      EGLint n = 0;
      if (query_devices && query_devices(0, nullptr, &n) && n > 0) {
        std::vector<EGLDeviceEXT> devices(n);
        query_devices(n, devices.data(), &n);
        std::vector<Candidate> nvidia, hardware, software;
        for (EGLint i = 0; i < n; ++i) {
          const char* ext = query_string ? query_string(devices[i], EGL_EXTENSIONS) : nullptr;
          const bool is_nv = has_token(ext, "EGL_NV_device_cuda");
          const bool is_sw = has_token(ext, "EGL_MESA_device_software");
          EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (d == EGL_NO_DISPLAY) continue;
          Candidate c{d, "egl (device " + std::to_string(i) + (is_nv ? ": NVIDIA" : is_sw ? ": software" : "") + ")"};
          (is_nv ? nvidia : is_sw ? software : hardware).push_back(c);
        }
        preferred.insert(preferred.end(), nvidia.begin(), nvidia.end());
        preferred.insert(preferred.end(), hardware.begin(), hardware.end());
        fallback = software;
      }
    }
    std::vector<Candidate> order = preferred;
    if ((force.empty() || force == "surfaceless") && has_token(client, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY) order.push_back({d, "egl (surfaceless)"});
    }
    order.insert(order.end(), fallback.begin(), fallback.end());
    if (order.empty())
      VFSD_THROW(BackendUnavailable, "egl: neither the device platform nor the Mesa surfaceless platform is "
                                     "available (client extensions: ", client, ")");
    std::string why;
    for (const auto& c : order) {
      std::string err;
      if (try_display(c, &err)) {
        description_ = c.description;
        load(&egl_proc);
        return;
      }
      why += (why.empty() ? "" : "; ") + c.description + ": " + err;
    }
    VFSD_THROW(BackendUnavailable, "egl: no GL 4.3+ core context could be created (", why, ")");
  }
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
    }
  }
  std::string name() const override { return "egl"; }
  void* proc_address(const char* fn) const override { return egl_proc(fn); }
  std::string description() const override { return description_; }
  void make_current() override {
    if (eglGetCurrentContext() == context_) return;
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      VFSD_THROW(BackendUnavailable, "egl: eglMakeCurrent failed: ", egl_error_name(eglGetError()));
  }

 private:
  bool try_display(const Candidate& c, std::string* err) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      *err = "eglInitialize: " + egl_error_name(eglGetError());
      return false;
    }
    const char* ext = eglQueryString(c.display, EGL_EXTENSIONS);
    if (!has_token(ext, "EGL_KHR_surfaceless_context")) {
      *err = "no EGL_KHR_surfaceless_context";
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      *err = "eglBindAPI(EGL_OPENGL_API): " + egl_error_name(eglGetError());
      return false;
    }
    EGLConfig config = nullptr;
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(c.display, config_attribs, &config, 1, &count) || count < 1) {
      if (has_token(ext, "EGL_KHR_no_config_context")) {
        config = nullptr;  // EGL_NO_CONFIG_KHR
      } else {
        *err = "no OpenGL-renderable EGL config";
        return false;
      }
    }
    static const int versions[][2] = {{4, 6}, {4, 5}, {4, 3}};
    for (const auto& v : versions) {
      const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, v[0], EGL_CONTEXT_MINOR_VERSION, v[1],
                                EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
      context_ = eglCreateContext(c.display, config, EGL_NO_CONTEXT, attribs);
      if (context_ != EGL_NO_CONTEXT) break;
    }
    if (context_ == EGL_NO_CONTEXT) {
      *err = "eglCreateContext(GL 4.3+ core): " + egl_error_name(eglGetError());
      return false;
    }
    display_ = c.display;
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      *err = "eglMakeCurrent(no surface): " + egl_error_name(eglGetError());
      eglDestroyContext(display_, context_);
      context_ = EGL_NO_CONTEXT;
      return false;
    }
    return true;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace vfsd::gpu::detail
