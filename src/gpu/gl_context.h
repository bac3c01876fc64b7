#pragma once
/// \file gl_context.h
/// Headless OpenGL 4.5 core contexts for compute work (STYLE R13: the device is an object passed in,
/// selected by name). Two providers: OSMesa (Mesa's off-screen library; default here, removed in
/// Mesa >= 25.1) and EGL (Mesa surfaceless platform, or the EGL device platform, preferring an NVIDIA
/// device when one is present). Every GL entry point is loaded through the provider's proc-address
/// function into GlFunctions; nothing links libGL.

#include <GL/glcorearb.h>

#include <memory>
#include <string>
#include <vector>

namespace vfsd::gpu {

// X(type, name): the GL entry points the compute backend uses.
#define VFSD_GL_FUNCTIONS(X)                                        \
  X(PFNGLGETSTRINGPROC, GetString)                                  \
  X(PFNGLGETSTRINGIPROC, GetStringi)                                \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                              \
  X(PFNGLGETINTEGERI_VPROC, GetIntegeri_v)                          \
  X(PFNGLGETINTEGER64VPROC, GetInteger64v)                          \
  X(PFNGLGETERRORPROC, GetError)                                    \
  X(PFNGLFINISHPROC, Finish)                                        \
  X(PFNGLCREATESHADERPROC, CreateShader)                            \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                            \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                          \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                              \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                    \
  X(PFNGLDELETESHADERPROC, DeleteShader)                            \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                          \
  X(PFNGLATTACHSHADERPROC, AttachShader)                            \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                              \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                            \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                  \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                          \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                \
  X(PFNGLUNIFORM1UIPROC, Uniform1ui)                                \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                          \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                \
  X(PFNGLBUFFERDATAPROC, BufferData)                                \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                          \
  X(PFNGLGETBUFFERSUBDATAPROC, GetBufferSubData)                    \
  X(PFNGLBINDBUFFERBASEPROC, BindBufferBase)                        \
  X(PFNGLBINDBUFFERRANGEPROC, BindBufferRange)                      \
  X(PFNGLDISPATCHCOMPUTEPROC, DispatchCompute)                      \
  X(PFNGLMEMORYBARRIERPROC, MemoryBarrier)                          \
  X(PFNGLGENQUERIESPROC, GenQueries)                                \
  X(PFNGLDELETEQUERIESPROC, DeleteQueries)                          \
  X(PFNGLBEGINQUERYPROC, BeginQuery)                                \
  X(PFNGLENDQUERYPROC, EndQuery)                                    \
  X(PFNGLGETQUERYOBJECTUI64VPROC, GetQueryObjectui64v)

/// The loaded entry points (members named without the gl prefix: gl.GetString(...)).
struct GlFunctions {
#define VFSD_GL_DECLARE(type, name) type name = nullptr;
  VFSD_GL_FUNCTIONS(VFSD_GL_DECLARE)
#undef VFSD_GL_DECLARE
};

/// What the context reports about itself (queried once after creation).
struct GlInfo {
  std::string vendor, renderer, version, glsl_version;
  int major = 0, minor = 0;
  bool fp64 = false;                  ///< doubles in shaders (GL >= 4.0 or GL_ARB_gpu_shader_fp64)
  long long max_ssbo_block_bytes = 0; ///< GL_MAX_SHADER_STORAGE_BLOCK_SIZE (128 MiB on llvmpipe)
  int ssbo_offset_alignment = 0;      ///< GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT
  int max_ubo_bytes = 0;              ///< GL_MAX_UNIFORM_BLOCK_SIZE
  int max_groups[3] = {0, 0, 0};      ///< GL_MAX_COMPUTE_WORK_GROUP_COUNT (65535 each on llvmpipe)
  int max_group_invocations = 0;      ///< GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS
  std::vector<std::string> extensions;
  bool has_extension(const std::string& name) const;
};

/// A current-able headless GL 4.3+ core context.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// "osmesa" or "egl".
  virtual std::string name() const = 0;
  /// A one-line description of how the context was made, e.g. "egl (surfaceless)" or
  /// "egl (device 0: NVIDIA)".
  virtual std::string description() const = 0;
  /// Makes the context current on the calling thread. \throw BackendUnavailable on failure.
  virtual void make_current() = 0;
  /// The provider's own entry-point lookup (OSMesaGetProcAddress / eglGetProcAddress), for modules that
  /// load GL functions beyond GlFunctions (the renderer). Returns nullptr for an unknown name.
  virtual void* proc_address(const char* name) const = 0;

  const GlFunctions& gl() const { return gl_; }
  const GlInfo& info() const { return info_; }

 protected:
  GlContext() = default;
  /// Loads every entry point (throws BackendUnavailable naming a missing one) and queries info().
  /// \pre the context is current.
  void load(void* (*loader)(const char*));

 private:
  GlFunctions gl_;
  GlInfo info_;
};

/// The provider names compiled into this build ("osmesa", "egl"), in default order.
std::vector<std::string> gl_context_names();

/// Creates and makes current a context. `name` is "osmesa", "egl" or "" / "auto"; for "" / "auto"
/// the environment variable VFSD_GL (osmesa|egl) decides, else the first provider in
/// gl_context_names() that works.
/// \throw InvalidInput for an unknown name (listing the valid ones);
///        BackendUnavailable when the context cannot be created (the message says why).
std::unique_ptr<GlContext> make_gl_context(const std::string& name = "");

namespace detail {
std::unique_ptr<GlContext> make_osmesa_context();  // gl_osmesa_context.cpp
std::unique_ptr<GlContext> make_egl_context();     // gl_egl_context.cpp
}  // namespace detail

/// Human name of a GL error code ("GL_INVALID_VALUE", ...).
const char* gl_error_name(GLenum error);

/// Throws BackendUnavailable "what: GL_... " if glGetError() reports an error.
void check_gl(const GlFunctions& gl, const char* what);

}  // namespace vfsd::gpu
