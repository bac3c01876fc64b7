#include "gpu/gl_context.h"

#include <cstdlib>
#include <cstring>

#include "core/errors.h"

namespace vfsd::gpu {

bool GlInfo::has_extension(const std::string& name) const {
  for (const auto& e : extensions)
    if (e == name) return true;
  return false;
}

void GlContext::load(void* (*loader)(const char*)) {
#define VFSD_GL_LOAD(type, fn)                                                                  \
  gl_.fn = reinterpret_cast<type>(loader("gl" #fn));                                            \
  if (!gl_.fn) VFSD_THROW(BackendUnavailable, name(), ": the GL entry point gl" #fn " is missing");
  VFSD_GL_FUNCTIONS(VFSD_GL_LOAD)
#undef VFSD_GL_LOAD
  auto str = [&](GLenum e) {
    const GLubyte* s = gl_.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
  };
  info_.vendor = str(GL_VENDOR);
  info_.renderer = str(GL_RENDERER);
  info_.version = str(GL_VERSION);
  info_.glsl_version = str(GL_SHADING_LANGUAGE_VERSION);
  gl_.GetIntegerv(GL_MAJOR_VERSION, &info_.major);
  gl_.GetIntegerv(GL_MINOR_VERSION, &info_.minor);
  GLint n = 0;
  gl_.GetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const GLubyte* e = gl_.GetStringi(GL_EXTENSIONS, static_cast<GLuint>(i));
    if (e) info_.extensions.emplace_back(reinterpret_cast<const char*>(e));
  }
  GLint64 block = 0;
  gl_.GetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &block);
  info_.max_ssbo_block_bytes = block;
  gl_.GetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &info_.ssbo_offset_alignment);
  gl_.GetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &info_.max_ubo_bytes);
  for (GLuint i = 0; i < 3; ++i) gl_.GetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, i, &info_.max_groups[i]);
  gl_.GetIntegerv(GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS, &info_.max_group_invocations);
  info_.fp64 = info_.major >= 4 || info_.has_extension("GL_ARB_gpu_shader_fp64");
  while (gl_.GetError() != GL_NO_ERROR) {
  }
  if (info_.major * 10 + info_.minor < 43)
    VFSD_THROW(BackendUnavailable, name(), ": GL ", info_.version, " on ", info_.renderer,
               " has no compute shaders (need GL 4.3 core)");
}

std::vector<std::string> gl_context_names() {
  std::vector<std::string> names;
#ifdef VFSD_GPU_HAVE_OSMESA
  names.push_back("osmesa");
#endif
#ifdef VFSD_GPU_HAVE_EGL
  names.push_back("egl");
#endif
  return names;
}

namespace {
std::unique_ptr<GlContext> make_named(const std::string& name) {
#ifdef VFSD_GPU_HAVE_OSMESA
  if (name == "osmesa") return detail::make_osmesa_context();
#endif
#ifdef VFSD_GPU_HAVE_EGL
  if (name == "egl") return detail::make_egl_context();
#endif
  std::string valid = "auto";
  for (const auto& n : gl_context_names()) valid += ", " + n;
  if (name == "osmesa" || name == "egl")
    VFSD_THROW(BackendUnavailable, "GL context '", name, "' is not compiled into this build (available: ", valid,
               ")");
  VFSD_THROW(InvalidInput, "unknown GL context '", name, "' (valid: ", valid, ")");
}
}  // namespace

std::unique_ptr<GlContext> make_gl_context(const std::string& requested) {
  std::string name = requested;
  if (name.empty() || name == "auto") {
    const char* env = std::getenv("VFSD_GL");
    name = env && *env ? env : "auto";
    if (name != "auto") {
      try {
        return make_named(name);
      } catch (const InvalidInput& e) {
        VFSD_THROW(InvalidInput, "environment variable VFSD_GL: ", e.what());
      }
    }
  }
  if (name != "auto") return make_named(name);
  const auto names = gl_context_names();
  if (names.empty()) VFSD_THROW(BackendUnavailable, "no GL context provider (OSMesa, EGL) in this build");
  std::string why;
  for (const auto& n : names) {
    try {
      return make_named(n);
    } catch (const BackendUnavailable& e) {
      why += std::string(why.empty() ? "" : "; ") + e.what();
    }
  }
  VFSD_THROW(BackendUnavailable, "no GL context could be created: ", why);
}

const char* gl_error_name(GLenum e) {
  switch (e) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    default: return "unknown GL error";
  }
}

void check_gl(const GlFunctions& gl, const char* what) {
  const GLenum e = gl.GetError();
  if (e != GL_NO_ERROR) {
    while (gl.GetError() != GL_NO_ERROR) {
    }
    VFSD_THROW(BackendUnavailable, what, ": ", gl_error_name(e), " (0x", std::hex, e, ")");
  }
}

}  // namespace vfsd::gpu
