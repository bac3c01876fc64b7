// The GL render engine: OpenGL 4.5 core on the shared headless context (gpu/gl_context.h), drawing
// into a multisampled FBO that is resolved and read back. Entry points beyond the compute set of
// GlFunctions are loaded here through the provider's own proc-address function.
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/errors.h"
#include "gpu/gl_context.h"
#include "render/engine.h"


namespace vfsd::render {

namespace {

#define VFSD_RENDER_GL(X)                                             \
  X(PFNGLGETSTRINGPROC, GetString)                                    \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                \
  X(PFNGLGETERRORPROC, GetError)                                      \
  X(PFNGLCREATESHADERPROC, CreateShader)                              \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                              \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                            \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                      \
  X(PFNGLDELETESHADERPROC, DeleteShader)                              \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                            \
  X(PFNGLATTACHSHADERPROC, AttachShader)                              \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                              \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                    \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                            \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                  \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                  \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                      \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                        \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                        \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                  \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                  \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                  \
  X(PFNGLBUFFERDATAPROC, BufferData)                                  \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                            \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)        \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                        \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                        \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                  \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                      \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                      \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)        \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)          \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                        \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                  \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                \
  X(PFNGLVIEWPORTPROC, Viewport)                                      \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                  \
  X(PFNGLCLEARPROC, Clear)                                            \
  X(PFNGLENABLEPROC, Enable)                                          \
  X(PFNGLDISABLEPROC, Disable)                                        \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                    \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                  \
  X(PFNGLFINISHPROC, Finish)

struct Gl {
#define VFSD_RENDER_DECLARE(type, name) type name = nullptr;
  VFSD_RENDER_GL(VFSD_RENDER_DECLARE)
#undef VFSD_RENDER_DECLARE
};


const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_color;
uniform mat4 u_mvp;
uniform mat4 u_view;
out vec3 v_normal;
out vec3 v_color;
out vec3 v_position;
void main() {
  gl_Position = u_mvp * vec4(in_position, 1.0);
  v_normal = mat3(u_view) * in_normal;
  v_position = (u_view * vec4(in_position, 1.0)).xyz;
  v_color = in_color;
}
)";

const char* kFragmentShader = R"(#version 450 core
in vec3 v_normal;
in vec3 v_color;
in vec3 v_position;
out vec4 out_color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(-v_position);
  if (dot(n, v) < 0.0) n = -n;  // two-sided lighting
  vec3 key = normalize(vec3(0.35, 0.55, 1.0));
  vec3 h = normalize(key + v);
  float diffuse = 0.62 * max(dot(n, key), 0.0) + 0.22 * max(dot(n, v), 0.0) + 0.18;
  float specular = 0.22 * pow(max(dot(n, h), 0.0), 48.0);
  out_color = vec4(min(v_color * diffuse + vec3(specular), vec3(1.0)), 1.0);
}
)";

class GlEngine final : public Engine {
 public:
  explicit GlEngine(const std::string& context_name) : ctx_(gpu::make_gl_context(context_name)) {
#define VFSD_RENDER_LOAD(type, fn)                                                 \
  gl_.fn = reinterpret_cast<type>(ctx_->proc_address("gl" #fn));                                 \
  if (!gl_.fn) VFSD_THROW(BackendUnavailable, "render: GL entry point gl" #fn " is missing");
    VFSD_RENDER_GL(VFSD_RENDER_LOAD)
#undef VFSD_RENDER_LOAD
    const auto& info = ctx_->info();
    description_ = "gl " + ctx_->description() + ": " + info.renderer + ", " + info.version;
    build_program();
  }
  ~GlEngine() override {
    if (program_) gl_.DeleteProgram(program_);
  }

  std::string name() const override { return "gl"; }
  std::string description() const override { return description_; }

  Image render(const Scene& scene, const RenderSettings& settings) override {
    VFSD_CHECK(settings.width >= 16 && settings.height >= 16 && settings.width <= 8192 && settings.height <= 8192,
               "render: image size ", settings.width, "x", settings.height, " out of range (16..8192)");
    ctx_->make_current();
    while (gl_.GetError() != GL_NO_ERROR) {
    }
    TriangleSoup main, overlay;
    tessellate_scene(scene, main, overlay);

    GLint max_samples = 0;
    gl_.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const int samples = std::clamp(settings.samples, 1, std::max(1, static_cast<int>(max_samples)));
    const int ss = samples >= 4 || settings.samples <= 1 ? 1 : 2;  // supersample when MSAA is weak
    const int W = settings.width * ss, H = settings.height * ss;

    // Framebuffers: multisampled colour + depth, resolved into a single-sample colour buffer.
    GLuint rb[3] = {0, 0, 0}, fbo[2] = {0, 0};
    gl_.GenRenderbuffers(3, rb);
    gl_.GenFramebuffers(2, fbo);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, rb[0]);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_RGBA8, W, H);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, rb[1]);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_DEPTH_COMPONENT24, W, H);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, rb[2]);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, W, H);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
    const GLenum status0 = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo[1]);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[2]);
    const GLenum status1 = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    auto cleanup = [&] {
      gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
      gl_.DeleteFramebuffers(2, fbo);
      gl_.DeleteRenderbuffers(3, rb);
    };
    if (status0 != GL_FRAMEBUFFER_COMPLETE || status1 != GL_FRAMEBUFFER_COMPLETE) {
      cleanup();
      VFSD_THROW(BackendUnavailable, "render: framebuffer incomplete (", samples, " samples, ", W, "x", H, ")");
    }

    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
    gl_.Viewport(0, 0, W, H);
    gl_.ClearColor(scene.background.r, scene.background.g, scene.background.b, 1.f);
    gl_.Enable(GL_DEPTH_TEST);
    gl_.DepthFunc(GL_LESS);
    if (samples > 1) gl_.Enable(GL_MULTISAMPLE);
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    const auto [mvp, view] = matrices(scene.camera, main, overlay, double(W) / H);
    gl_.UseProgram(program_);
    gl_.UniformMatrix4fv(gl_.GetUniformLocation(program_, "u_mvp"), 1, GL_FALSE, mvp.data());
    gl_.UniformMatrix4fv(gl_.GetUniformLocation(program_, "u_view"), 1, GL_FALSE, view.data());
    draw(main);
    gl_.Clear(GL_DEPTH_BUFFER_BIT);
    draw(overlay);

    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo[0]);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo[1]);
    gl_.BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo[1]);
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(W) * H * 4);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.ReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    gl_.Finish();
    const GLenum err = gl_.GetError();
    cleanup();
    if (err != GL_NO_ERROR) VFSD_THROW(BackendUnavailable, "render: GL error ", gpu::gl_error_name(err), " while drawing");

    Image image(settings.width, settings.height);
    for (int y = 0; y < settings.height; ++y)
      for (int x = 0; x < settings.width; ++x) {
        int acc[3] = {0, 0, 0};
        for (int sy = 0; sy < ss; ++sy)
          for (int sx = 0; sx < ss; ++sx) {
            const std::uint8_t* p = &rgba[((static_cast<std::size_t>(H - 1 - (y * ss + sy))) * W + x * ss + sx) * 4];
            for (int c = 0; c < 3; ++c) acc[c] += p[c];
          }
        std::uint8_t* q = image.at(x, y);
        for (int c = 0; c < 3; ++c) q[c] = static_cast<std::uint8_t>((acc[c] + ss * ss / 2) / (ss * ss));
      }
    draw_decorations(image, scene);
    return image;
  }

 private:
  void build_program() {
    auto compile = [&](GLenum type, const char* src, const char* what) {
      GLuint s = gl_.CreateShader(type);
      gl_.ShaderSource(s, 1, &src, nullptr);
      gl_.CompileShader(s);
      GLint ok = 0;
      gl_.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
      if (!ok) {
        char log[4096] = {0};
        gl_.GetShaderInfoLog(s, sizeof log, nullptr, log);
        gl_.DeleteShader(s);
        VFSD_THROW(BackendUnavailable, "render: ", what, " shader failed to compile: ", log);
      }
      return s;
    };
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader, "vertex");
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader, "fragment");
    program_ = gl_.CreateProgram();
    gl_.AttachShader(program_, vs);
    gl_.AttachShader(program_, fs);
    gl_.LinkProgram(program_);
    gl_.DeleteShader(vs);
    gl_.DeleteShader(fs);
    GLint ok = 0;
    gl_.GetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {0};
      gl_.GetProgramInfoLog(program_, sizeof log, nullptr, log);
      VFSD_THROW(BackendUnavailable, "render: program failed to link: ", log);
    }
  }

  static std::pair<Eigen::Matrix4f, Eigen::Matrix4f> matrices(const Camera& cam, const TriangleSoup& a,
                                                              const TriangleSoup& b, double aspect) {
    const Eigen::Vector3d f = (cam.target - cam.eye).normalized();
    VFSD_CHECK(f.allFinite(), "camera: eye and target coincide");
    Eigen::Vector3d s = f.cross(cam.up);
    VFSD_CHECK(s.norm() > 1e-12, "camera: up is parallel to the view direction");
    s.normalize();
    const Eigen::Vector3d u = s.cross(f);
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
    view.block<1, 3>(0, 0) = s.transpose();
    view.block<1, 3>(1, 0) = u.transpose();
    view.block<1, 3>(2, 0) = -f.transpose();
    view(0, 3) = -s.dot(cam.eye);
    view(1, 3) = -u.dot(cam.eye);
    view(2, 3) = f.dot(cam.eye);
    // Depth range from the extent of everything drawn along the view direction.
    double zmin = 1e300, zmax = -1e300;
    for (const TriangleSoup* soup : {&a, &b})
      for (std::size_t i = 0; i < soup->vertices(); ++i) {
        const Eigen::Vector3d p(soup->position[3 * i], soup->position[3 * i + 1], soup->position[3 * i + 2]);
        const double z = (p - cam.eye).dot(f);
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
      }
    if (zmin > zmax) zmin = 0.1, zmax = 10.0;
    const double span = std::max(zmax - zmin, 1e-6);
    const double zfar = zmax + 0.05 * span;
    const double znear = std::max(zmin - 0.05 * span, zfar * 1e-4);
    const double t = 1.0 / std::tan(cam.fov_y_deg * M_PI / 360.0);
    Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
    proj(0, 0) = t / aspect;
    proj(1, 1) = t;
    proj(2, 2) = -(zfar + znear) / (zfar - znear);
    proj(2, 3) = -2.0 * zfar * znear / (zfar - znear);
    proj(3, 2) = -1.0;
    return {(proj * view).cast<float>(), view.cast<float>()};
  }

  void draw(const TriangleSoup& soup) {
    if (soup.vertices() == 0) return;
    GLuint vao = 0, vbo[3] = {0, 0, 0};
    gl_.GenVertexArrays(1, &vao);
    gl_.BindVertexArray(vao);
    gl_.GenBuffers(3, vbo);
    const std::vector<float>* data[3] = {&soup.position, &soup.normal, &soup.color};
    for (GLuint i = 0; i < 3; ++i) {
      gl_.BindBuffer(GL_ARRAY_BUFFER, vbo[i]);
      gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data[i]->size() * sizeof(float)), data[i]->data(),
                     GL_STATIC_DRAW);
      gl_.VertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      gl_.EnableVertexAttribArray(i);
    }
    gl_.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(soup.vertices()));
    gl_.BindVertexArray(0);
    gl_.DeleteBuffers(3, vbo);
    gl_.DeleteVertexArrays(1, &vao);
  }

  std::unique_ptr<gpu::GlContext> ctx_;
  Gl gl_;
  GLuint program_ = 0;
  std::string description_;
};

}  // namespace

std::vector<std::string> gl_engine_context_names() { return gpu::gl_context_names(); }

std::unique_ptr<Engine> make_gl_engine(const std::string& context_name) {
  return std::make_unique<GlEngine>(context_name);
}

}  // namespace vfsd::render
