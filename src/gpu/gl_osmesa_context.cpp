// OSMesa provider: Mesa's off-screen library (llvmpipe). A 4×4 colour buffer is required even for
// compute work (docs/baselines.md §3). OSMesa was removed in Mesa 25.1; EGL surfaceless replaces it.
#include <GL/osmesa.h>

#include <vector>

#include "core/errors.h"
#include "gpu/gl_context.h"

namespace vfsd::gpu::detail {
namespace {

void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() : framebuffer_(4 * 4 * 4) {
    static const int versions[][2] = {{4, 6}, {4, 5}, {4, 3}};
    for (const auto& v : versions) {
      const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_PROFILE,
                             OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, v[0],
                             OSMESA_CONTEXT_MINOR_VERSION, v[1], 0};
      ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
      if (ctx_) break;
    }
    if (!ctx_)
      VFSD_THROW(BackendUnavailable,
                 "osmesa: OSMesaCreateContextAttribs failed for a GL 4.3+ core profile (is Mesa's llvmpipe "
                 "built with LLVM? try VFSD_GL=egl)");
    make_current();
    load(&osmesa_proc);
  }
  ~OsmesaContext() override {
    if (ctx_) OSMesaDestroyContext(ctx_);
  }
  std::string name() const override { return "osmesa"; }
  void* proc_address(const char* fn) const override { return osmesa_proc(fn); }
  std::string description() const override { return "osmesa (off-screen Mesa)"; }
  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, framebuffer_.data(), GL_UNSIGNED_BYTE, 4, 4))
      VFSD_THROW(BackendUnavailable, "osmesa: OSMesaMakeCurrent failed");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> framebuffer_;
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace vfsd::gpu::detail
