#include "gpu/glsl_deformer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/errors.h"
#include "core/timer.h"
#include "deform/problem_field.h"
#include "deform/vfsd_deformer.h"
#include "field/motion_fields.h"
#include "gpu/gl_context.h"
#include "gpu/gl_program.h"
#include "gpu/path_line_status.h"
#include "gpu/shader_sources.h"
#include "mesh/mesh.h"

namespace vfsd::gpu {

namespace {

constexpr int kFieldTranslation = 0, kFieldRotation = 1, kFieldTwist = 2;
constexpr int kMotionTranslation = 0, kMotionRotation = 1;

int motion_kind_of(const RigidMotion& motion) {
  return motion.kind == RigidMotion::Kind::Translation ? kMotionTranslation : kMotionRotation;
}
int field_kind_of(const MotionField& mf) {
  return mf.kind == FieldKind::Translation ? kFieldTranslation
         : mf.kind == FieldKind::Rotation  ? kFieldRotation
                                           : kFieldTwist;
}

// Writes the std140 Params block of vfsd.comp; T is the shader's REAL.
template <class T>
class ParamsWriter {
 public:
  explicit ParamsWriter(int max_seg) : max_seg_(max_seg), bytes_(size_bytes(max_seg), 0) {}
  static size_t vec4_bytes() { return 4 * sizeof(T); }
  static size_t size_bytes(int max_seg) {
    const size_t n = (4 * static_cast<size_t>(max_seg) + 7) * vec4_bytes() + 2 * 16;
    return (n + 63) / 64 * 64;
  }
  void seg_p(int i, const Eigen::Vector3d& p, double w) { vec4(i, p, w); }
  void seg_s(int i, const Eigen::Vector3d& s, double w) { vec4(2 * max_seg_ + i, s, w); }
  // Named VEC4 members follow the two arrays: index 0 = field_centre ... 6 = integ2.
  void member(int m, const Eigen::Vector3d& v, double w) { vec4(4 * max_seg_ + m, v, w); }
  void member(int m, double a, double b, double c, double d) { vec4(4 * max_seg_ + m, Eigen::Vector3d(a, b, c), d); }
  void ivec4(int m, int a, int b, int c, int d) {
    const int v[4] = {a, b, c, d};
    std::memcpy(bytes_.data() + (4 * max_seg_ + 7) * vec4_bytes() + 16 * m, v, sizeof v);
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  void vec4(int slot, const Eigen::Vector3d& v, double w) {
    const T x[4] = {static_cast<T>(v.x()), static_cast<T>(v.y()), static_cast<T>(v.z()), static_cast<T>(w)};
    std::memcpy(bytes_.data() + slot * vec4_bytes(), x, sizeof x);
  }
  int max_seg_;
  std::vector<unsigned char> bytes_;
};

template <class T>
std::vector<unsigned char> build_params(const Problem& P, const RigidMotion& motion, const MotionField& mf,
                                        const ShaderFrame& frame, int max_seg) {
  ParamsWriter<T> w(max_seg);
  const double s = frame.scale, s2 = s * s;
  const bool single = sizeof(T) == sizeof(float);
  const auto put = [&](const PolygonDistance& poly, int base) {
    const auto& segs = poly.segments();
    for (size_t j = 0; j < segs.size(); ++j) {
      const Segment& g = segs[j];
      const Eigen::Vector3d p = frame.to_local(g.p);
      const Eigen::Vector3d sv = g.degenerate ? Eigen::Vector3d::Zero().eval() : (g.s / s).eval();
      // On the curve: the double tolerance in frame units, widened in float to a few float ulps of the
      // segment's coordinates (as the CPU float kernel does, field_kernel.cpp).
      double tol = g.on_curve_tol / s;
      if (single) tol = std::max(tol, 8.0 * std::numeric_limits<float>::epsilon() * (p.norm() + sv.norm()));
      w.seg_p(base + static_cast<int>(j), p, g.degenerate ? 0.0 : g.inv_len2 * s2);
      w.seg_s(base + static_cast<int>(j), sv, tol);
    }
  };
  put(P.boundaries.inner, 0);
  put(P.boundaries.outer, max_seg);
  const BlendParams& bp = P.boundaries.params;
  const IntegratorSettings& is = P.integration;
  const bool translation = motion.kind == RigidMotion::Kind::Translation;
  // Magnitudes in frame units: L is a speed (length per unit t), θ has no unit, β = Θ/(4 s_h) is an
  // inverse length (docs/method.md §4d; the velocity in the frame is v(o + s·x', t)/s).
  const double magnitude = mf.kind == FieldKind::Translation ? mf.magnitude / s
                           : mf.kind == FieldKind::Rotation  ? mf.magnitude
                                                             : mf.magnitude * s;
  w.member(0, frame.to_local(mf.centre), 0.0);
  w.member(1, mf.direction, magnitude);
  w.member(2, frame.to_local(motion.centre), translation ? 0.0 : motion.angle);
  w.member(3, translation ? (motion.offset / s).eval() : motion.axis, 0.0);
  w.member(4, bp.t_inner / s, bp.t_outer / s, bp.w_inner, bp.w_outer);
  w.member(5, is.atol / s, is.h_initial, is.h_max, is.h_min);  // atol is a length; the steps are in t
  const double t_last = 1.0 - 1e-14 * 1.0;  // t1 − 1e−14·span with [t0, t1] = [0, 1]
  const double tiny = single ? 1e-30 : 1e-300;
  // c = L/s: the CPU holds L·F to atol in mesh units (deform/flow_gradient.cpp), the frame holds positions
  // and atol divided by s, so c·F against atol/s is the same error ratio and the same step sequence.
  const double length = P.bbox_diagonal > 0.0 ? P.bbox_diagonal : 1.0;
  w.member(6, t_last, 1.0 / is.rk4_steps, tiny, length / s);
  w.ivec4(0, static_cast<int>(P.boundaries.inner.segments().size()),
          static_cast<int>(P.boundaries.outer.segments().size()), P.boundaries.inner.k(), is.max_steps);
  w.ivec4(1, is.method == Integrator::Rk4 ? 1 : 0, is.rk4_steps, 7, 0);  // z: the sentinel's trip count
  return w.bytes();
}

}  // namespace

ShaderFrame ShaderFrame::of(const Boundaries& b) {
  ShaderFrame f;
  f.origin = 0.5 * (b.inner.barycenter() + b.outer.barycenter());
  double extent = 0.0;
  for (const PolygonDistance* poly : {&b.inner, &b.outer})
    for (const auto& p : poly->points()) extent = std::max(extent, (p - f.origin).norm());
  // A power of two, so that scaling is exact and only the shift rounds.
  f.scale = extent > 0.0 && std::isfinite(extent) ? std::exp2(std::ceil(std::log2(extent))) : 1.0;
  return f;
}

struct GlslDeformer::Buffers {
  const GlFunctions* gl = nullptr;
  GLuint params = 0, in_pos = 0, out_pos = 0, out_stats = 0, query = 0;
  GLuint out_grad = 0;  ///< JACOBIAN variant: 3 vec4 per support vertex, allocated on first use
  GLuint pass_state = 0, pass_counters = 0;  ///< between passes (vfsd.comp), allocated on first use
  size_t params_bytes = 0, pass_state_bytes = 0;
  ~Buffers() {
    const GLuint b[4] = {params, in_pos, out_pos, out_stats};
    gl->DeleteBuffers(4, b);
    for (GLuint id : {out_grad, pass_state, pass_counters})
      if (id) gl->DeleteBuffers(1, &id);
    if (query) gl->DeleteQueries(1, &query);
  }
};

void GlslSettings::validate() const {
  VFSD_CHECK(precision == "float" || precision == "double", "glsl: precision must be 'float' or 'double', got '",
             precision, "'");
  VFSD_CHECK(work_group_size >= 1 && work_group_size <= 1024, "glsl: work_group_size must be in [1, 1024], got ",
             work_group_size);
  VFSD_CHECK(max_chunk_bytes >= 0, "glsl: max_chunk_bytes must be >= 0, got ", max_chunk_bytes);
  VFSD_CHECK(max_groups_x >= 0, "glsl: max_groups_x must be >= 0, got ", max_groups_x);
  VFSD_CHECK(pass_steps >= 0, "glsl: pass_steps must be >= 0, got ", pass_steps);
}

GlslDeformer::GlslDeformer(GlslSettings settings)
    : settings_(std::move(settings)), front_("vfsd (glsl)", settings_.preflight, settings_.compute_normals) {
  settings_.validate();
  use_double_ = settings_.precision == "double";
  context_ = make_gl_context(settings_.context);
  const GlInfo& info = context_->info();
  if (use_double_ && !info.fp64)
    VFSD_THROW(BackendUnavailable, "glsl: precision 'double' needs GL_ARB_gpu_shader_fp64, which ", info.renderer,
               " (", info.version, ") does not offer; use --precision float");
  if (info.max_group_invocations > 0 && settings_.work_group_size > info.max_group_invocations)
    VFSD_THROW(InvalidInput, "glsl: work_group_size ", settings_.work_group_size, " exceeds the driver limit ",
               info.max_group_invocations, " (GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS)");
}

GlslDeformer::~GlslDeformer() {
  if (!context_) return;
  try {
    context_->make_current();
  } catch (...) {
    return;  // cannot free GL objects without the context; it goes with them
  }
  program_.reset();
  jacobian_program_.reset();
  buffers_.reset();
}

std::string GlslDeformer::renderer() const { return context_->info().renderer; }
std::string GlslDeformer::gl_version() const { return context_->info().version; }
std::string GlslDeformer::context_description() const { return context_->description(); }

std::vector<std::pair<std::string, std::string>> GlslDeformer::backend_info() const {
  const GlInfo& info = context_->info();
  return {{"gl_context", context_->description()},
          {"gl_vendor", info.vendor},
          {"gl_renderer", info.renderer},
          {"gl_version", info.version},
          {"glsl_version", info.glsl_version},
          {"precision", settings_.precision},
          {"work_group_size", std::to_string(settings_.work_group_size)},
          {"chunks", std::to_string(chunks_)},
          {"dispatches", std::to_string(dispatches_)},
          {"passes", std::to_string(passes_)},
          {"pass_attempts", std::to_string(pass_attempts_)}};
}

std::vector<std::pair<std::string, double>> GlslDeformer::timing_split_ms() const {
  return {{"compile", timing_.compile},     {"rest_upload", timing_.rest_upload},
          {"upload", timing_.upload},       {"dispatch", timing_.dispatch},
          {"dispatch_gpu", timing_.dispatch_gpu}, {"readback", timing_.readback},
          {"normals", timing_.normals}};
}

std::unique_ptr<GlProgram> GlslDeformer::compile_variant(int field_kind, int motion_kind, bool jacobian,
                                                         double& ms) const {
  const int integrator = front_.problem().integration.method == Integrator::Rk4 ? 1 : 0;
  std::string preamble = "#version 450 core\n";
  preamble += "#define VFSD_DOUBLE " + std::string(use_double_ ? "1" : "0") + "\n";
  preamble += "#define MAX_SEG " + std::to_string(max_seg_) + "\n";
  preamble += "#define K_EXP " + std::to_string(front_.problem().boundaries.inner.k()) + "\n";
  preamble += "#define FIELD_KIND " + std::to_string(field_kind) + "\n";
  preamble += "#define MOTION_KIND " + std::to_string(motion_kind) + "\n";
  preamble += "#define WG_SIZE " + std::to_string(settings_.work_group_size) + "\n";
  preamble += "#define INTEGRATOR " + std::to_string(integrator) + "\n";
  preamble += "#define JACOBIAN " + std::string(jacobian ? "1" : "0") + "\n";
  auto program = std::make_unique<GlProgram>(context_->gl(), "vfsd.comp", preamble, shader_source("vfsd.comp"));
  ms = program->build_ms();
  return program;
}

void GlslDeformer::build_program(int field_kind, int motion_kind) {
  const int integrator = front_.problem().integration.method == Integrator::Rk4 ? 1 : 0;
  const int key = (field_kind * 2 + motion_kind) * 2 + integrator;
  if (program_ && program_key_ == key) return;
  program_.reset();
  double ms = 0.0;
  program_ = compile_variant(field_kind, motion_kind, false, ms);
  program_key_ = key;
  timing_.compile += ms;
}

void GlslDeformer::build_jacobian_program(int field_kind, int motion_kind) {
  const int integrator = front_.problem().integration.method == Integrator::Rk4 ? 1 : 0;
  const int key = (field_kind * 2 + motion_kind) * 2 + integrator;
  if (jacobian_program_ && jacobian_program_key_ == key) return;
  jacobian_program_.reset();
  double ms = 0.0;
  jacobian_program_ = compile_variant(field_kind, motion_kind, true, ms);
  jacobian_program_key_ = key;
  jacobian_timing_.compile += ms;
}

double GlslDeformer::gradient_scale() const {
  const Problem& P = front_.problem();
  const double c = (P.bbox_diagonal > 0.0 ? P.bbox_diagonal : 1.0) / frame_.scale;
  return use_double_ ? c : static_cast<double>(static_cast<float>(c));
}

void GlslDeformer::release_buffers() { buffers_.reset(); }

void GlslDeformer::prepare(std::shared_ptr<const Problem> problem) {
  Stopwatch watch;
  front_.prepare(std::move(problem));  // \throw InvalidInput "vfsd (glsl): no problem given"
  context_->make_current();
  const GlFunctions& gl = context_->gl();
  const GlInfo& info = context_->info();
  const Problem& P = front_.problem();
  // Float path lines at a tolerance float cannot resolve: 300 steps per path line at 1e-11 on the 90°
  // cylinder bend (43 at 1e-10, 17.9 at 1e-9), the CPU's float kernel likewise (kSingleMinTolerance).
  if (!use_double_ && tolerance_below_float_reach(P))
    VFSD_THROW(InvalidInput, "glsl: tolerance ", P.integration.atol / P.bbox_diagonal, " (relative to the diagonal) is "
               "below what float path lines resolve (", kSingleMinTolerance, "); use --precision double");
  const std::vector<int>& support = front_.support();
  timing_ = {};
  frame_ = ShaderFrame::of(P.boundaries);
  max_seg_ = static_cast<int>(
      std::max(P.boundaries.inner.segments().size(), P.boundaries.outer.segments().size()));
  {
    // Half of llvmpipe's 65,535 loop iterations per invocation (glsl_deformer.h, pass_attempts()).
    const long long segments = static_cast<long long>(P.boundaries.inner.segments().size() +
                                                      P.boundaries.outer.segments().size());
    const long long per_step = (P.integration.method == Integrator::Rk4 ? 4 : 6) * (segments + 2) + 2;
    pass_attempts_ = settings_.pass_steps > 0 ? settings_.pass_steps
                                              : static_cast<int>(std::max(1LL, 32768LL / per_step));
  }
  const size_t params_bytes = use_double_ ? ParamsWriter<double>::size_bytes(max_seg_)
                                          : ParamsWriter<float>::size_bytes(max_seg_);
  if (info.max_ubo_bytes > 0 && params_bytes > static_cast<size_t>(info.max_ubo_bytes))
    VFSD_THROW(InvalidInput, "vfsd (glsl): polygons with ", max_seg_, " points need a ", params_bytes,
               "-byte uniform block, over the driver limit of ", info.max_ubo_bytes,
               " bytes (GL_MAX_UNIFORM_BLOCK_SIZE); use fewer boundary points or the cpu backend");

  // The shader variant for this problem's motion (the kind does not change with the amount).
  program_.reset();
  program_key_ = -1;
  jacobian_program_.reset();
  jacobian_program_key_ = -1;
  if (!P.motion.is_identity()) {
    const int motion_kind = P.motion.kind == RigidMotion::Kind::Translation ? kMotionTranslation : kMotionRotation;
    const int field_kind = motion_kind == kMotionTranslation ? kFieldTranslation
                           : P.quadratic_twist               ? kFieldTwist
                                                             : kFieldRotation;
    build_program(field_kind, motion_kind);
  }

  Stopwatch upload;
  release_buffers();
  buffers_ = std::make_unique<Buffers>();
  Buffers& B = *buffers_;
  B.gl = &gl;
  GLuint ids[4];
  gl.GenBuffers(4, ids);
  B.params = ids[0];
  B.in_pos = ids[1];
  B.out_pos = ids[2];
  B.out_stats = ids[3];
  gl.GenQueries(1, &B.query);
  B.params_bytes = params_bytes;
  gl.BindBuffer(GL_UNIFORM_BUFFER, B.params);
  gl.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(params_bytes), nullptr, GL_DYNAMIC_DRAW);
  const size_t ns = support.size();
  const size_t vec4 = vec4_bytes();
  if (ns > 0) {
    std::vector<unsigned char> rest(ns * vec4, 0);
    for (size_t i = 0; i < ns; ++i) {
      const Eigen::Vector3d x = frame_.to_local(P.rest.V.row(support[i]).transpose());
      if (use_double_) {
        const double v[4] = {x(0), x(1), x(2), 0.0};
        std::memcpy(rest.data() + i * vec4, v, sizeof v);
      } else {
        const float v[4] = {static_cast<float>(x(0)), static_cast<float>(x(1)), static_cast<float>(x(2)), 0.0f};
        std::memcpy(rest.data() + i * vec4, v, sizeof v);
      }
    }
    gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, B.in_pos);
    gl.BufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(rest.size()), rest.data(), GL_STATIC_DRAW);
    gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, B.out_pos);
    gl.BufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(ns * vec4), nullptr, GL_STREAM_READ);
    gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, B.out_stats);
    gl.BufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(ns * 16), nullptr, GL_STREAM_READ);
    gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  }
  check_gl(gl, "vfsd (glsl): buffer allocation/upload");
  gl.Finish();
  timing_.rest_upload = upload.elapsed_ms();
  setup_ms_ = watch.elapsed_ms();
}

DeformResult GlslDeformer::deform(double amount) {
  require_deformable(front_.prepared(), amount);
  const double compile = timing_.compile, rest_upload = timing_.rest_upload;
  timing_ = {};
  timing_.compile = compile;
  timing_.rest_upload = rest_upload;
  chunks_ = 0;
  dispatches_ = 0;
  passes_ = 0;
  DeformResult result = front_.deform(amount, [this](const SupportPathLines& lines) { integrate_support(lines); });
  timing_.normals = result.normals_ms;
  return result;
}

void GlslDeformer::integrate_support(const SupportPathLines& lines) {
  const size_t ns = lines.support.size();
  if (ns == 0) return;
  context_->make_current();
  upload_params(lines.motion, make_motion_field(lines.problem, lines.motion));
  const DispatchTimes d = dispatch(ns, *program_, false);
  timing_.dispatch = d.wall;
  timing_.dispatch_gpu = d.gpu;
  chunks_ = d.chunks;
  dispatches_ = d.dispatches;
  passes_ = d.passes;
  read_back(lines);
}

void GlslDeformer::upload_params(const RigidMotion& motion, const MotionField& mf) {
  build_program(field_kind_of(mf), motion_kind_of(motion));
  timing_.upload = write_params(motion, mf);
  context_->gl().UseProgram(program_->id());
}

double GlslDeformer::write_params(const RigidMotion& motion, const MotionField& mf) {
  const GlFunctions& gl = context_->gl();
  const Problem& P = front_.problem();
  const Buffers& B = *buffers_;
  Stopwatch phase;
  const std::vector<unsigned char> params = use_double_ ? build_params<double>(P, motion, mf, frame_, max_seg_)
                                                        : build_params<float>(P, motion, mf, frame_, max_seg_);
  gl.BindBuffer(GL_UNIFORM_BUFFER, B.params);
  gl.BufferSubData(GL_UNIFORM_BUFFER, 0, static_cast<GLsizeiptr>(params.size()), params.data());
  gl.BindBufferBase(GL_UNIFORM_BUFFER, 0, B.params);
  check_gl(gl, "vfsd (glsl): parameter upload");
  gl.Finish();
  return phase.elapsed_ms();
}

size_t GlslDeformer::chunk_vertices(size_t vec4s_per_vertex) const {
  // Every bound SSBO range stays within the binding limit; offsets respect the alignment.
  const GlInfo& info = context_->info();
  const long long limit = settings_.max_chunk_bytes > 0
                              ? std::min<long long>(settings_.max_chunk_bytes, info.max_ssbo_block_bytes > 0
                                                                                   ? info.max_ssbo_block_bytes
                                                                                   : settings_.max_chunk_bytes)
                              : (info.max_ssbo_block_bytes > 0 ? info.max_ssbo_block_bytes : (128LL << 20));
  const size_t granule = std::max<size_t>(64, static_cast<size_t>(std::max(1, info.ssbo_offset_alignment)));
  const size_t chunk = static_cast<size_t>(limit) / (vec4s_per_vertex * vec4_bytes()) / granule * granule;
  if (chunk == 0)
    VFSD_THROW(InvalidInput, "vfsd (glsl): SSBO chunk limit of ", limit, " bytes holds fewer than ", granule,
               " vertices");
  return chunk;
}

GlslDeformer::DispatchTimes GlslDeformer::dispatch(size_t ns, const GlProgram& program, bool gradients) {
  const GlFunctions& gl = context_->gl();
  Buffers& B = *buffers_;
  DispatchTimes times;
  Stopwatch phase;
  gl.UseProgram(program.id());
  const size_t vec4 = vec4_bytes();
  // Per vertex between passes: state x and FSAL stage k1 (1 vec4 each, 4 with the JACOBIAN matrix) and the
  // controller (vfsd.comp, PassState).
  const size_t slots = gradients ? 9 : 3;
  const size_t chunk = chunk_vertices((gradients ? 3 : 1) + slots);
  if (B.pass_state_bytes < ns * slots * vec4) {
    if (!B.pass_state) gl.GenBuffers(1, &B.pass_state);
    B.pass_state_bytes = ns * slots * vec4;
    gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, B.pass_state);
    gl.BufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(B.pass_state_bytes), nullptr, GL_DYNAMIC_COPY);
  }
  if (!B.pass_counters) {
    gl.GenBuffers(1, &B.pass_counters);
    gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, B.pass_counters);
    gl.BufferData(GL_SHADER_STORAGE_BUFFER, 2 * sizeof(GLuint), nullptr, GL_DYNAMIC_READ);
  }
  gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  gl.BindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, B.pass_counters);
  check_gl(gl, "vfsd (glsl): pass buffers");
  const GLint loc_count = gl.GetUniformLocation(program.id(), "u_count");
  const GLint loc_pass = gl.GetUniformLocation(program.id(), "u_pass");
  const GLint loc_attempts = gl.GetUniformLocation(program.id(), "u_attempts");
  const int max_steps = front_.problem().integration.method == Integrator::Rk4 ? front_.problem().integration.rk4_steps
                                                                               : front_.problem().integration.max_steps;
  gl.BeginQuery(GL_TIME_ELAPSED, B.query);
  for (size_t start = 0; start < ns; start += chunk) {
    const size_t count = std::min(chunk, ns - start);
    gl.BindBufferRange(GL_SHADER_STORAGE_BUFFER, 0, B.in_pos, static_cast<GLintptr>(start * vec4),
                       static_cast<GLsizeiptr>(count * vec4));
    gl.BindBufferRange(GL_SHADER_STORAGE_BUFFER, 1, B.out_pos, static_cast<GLintptr>(start * vec4),
                       static_cast<GLsizeiptr>(count * vec4));
    gl.BindBufferRange(GL_SHADER_STORAGE_BUFFER, 2, B.out_stats, static_cast<GLintptr>(start * 16),
                       static_cast<GLsizeiptr>(count * 16));
    if (gradients)
      gl.BindBufferRange(GL_SHADER_STORAGE_BUFFER, 3, B.out_grad, static_cast<GLintptr>(start * 3 * vec4),
                         static_cast<GLsizeiptr>(count * 3 * vec4));
    gl.BindBufferRange(GL_SHADER_STORAGE_BUFFER, 4, B.pass_state, static_cast<GLintptr>(start * slots * vec4),
                       static_cast<GLsizeiptr>(count * slots * vec4));
    gl.Uniform1ui(loc_count, static_cast<GLuint>(count));
    check_gl(gl, "vfsd (glsl): binding chunk");
    ++times.chunks;
    // Passes until no path line of the chunk is left (glsl_deformer.h): pass 0 starts every path line, later
    // passes continue the ones that saved their state. A path line that ran into the loop budget kept its
    // state; it repeats with half the steps per pass (in pass 0, every path line starts over).
    GLuint pass = 0;
    for (long long passes = 0;; ++passes) {
      if (passes > 64 + 2LL * (max_steps + 1))
        VFSD_THROW(BackendUnavailable, "vfsd (glsl): the path lines of chunk ", times.chunks, " did not finish in ",
                   passes, " passes (", pass_attempts_, " steps per pass)");
      const GLuint zero[2] = {0, 0};
      gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, B.pass_counters);
      gl.BufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof zero, zero);
      gl.Uniform1ui(loc_pass, pass);
      // At most 2^30, so that the shader's step index plus the attempts cannot overflow an int.
      gl.Uniform1ui(loc_attempts, static_cast<GLuint>(std::min(pass_attempts_, 1 << 30)));
      dispatch_chunk(count, program, times);
      ++times.passes;
      gl.MemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
      GLuint left[2] = {0, 0};  // unfinished, retry
      gl.GetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof left, left);
      gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
      check_gl(gl, "vfsd (glsl): pass counters");
      if (left[1] > 0) {
        if (pass_attempts_ == 1)
          VFSD_THROW(BackendUnavailable, "vfsd (glsl): ", left[1], " path lines ran out of the driver's loop budget "
                     "within one integration step (", context_->info().renderer, ")");
        pass_attempts_ = std::max(1, pass_attempts_ / 2);
        if (pass == 0) continue;
      }
      if (left[0] == 0 && left[1] == 0) break;
      ++pass;
    }
  }
  gl.EndQuery(GL_TIME_ELAPSED);
  gl.MemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
  gl.Finish();
  times.wall = phase.elapsed_ms();
  GLuint64 ns_elapsed = 0;
  gl.GetQueryObjectui64v(B.query, GL_QUERY_RESULT, &ns_elapsed);
  times.gpu = static_cast<double>(ns_elapsed) * 1e-6;
  // llvmpipe's GL_TIME_ELAPSED does not time compute work (it returns nonsense): keep the GPU time
  // only when it is consistent with the wall clock, else report 0 (unavailable).
  if (!(times.gpu > 0.0 && times.gpu <= 1.05 * times.wall + 0.5)) times.gpu = 0.0;
  return times;
}

void GlslDeformer::dispatch_chunk(size_t count, const GlProgram& program, DispatchTimes& times) {
  // A 2-D grid of at most max_x × max_y groups per dispatch, as many dispatches as the chunk needs.
  const GlFunctions& gl = context_->gl();
  const GlInfo& info = context_->info();
  const long long max_x = std::max(1, settings_.max_groups_x > 0
                                          ? std::min(settings_.max_groups_x, std::max(1, info.max_groups[0]))
                                          : std::max(1, info.max_groups[0]));
  const long long max_y = std::max(1, info.max_groups[1]);
  const GLint loc_base = gl.GetUniformLocation(program.id(), "u_base");
  const long long wg = settings_.work_group_size;
  const long long groups = (static_cast<long long>(count) + wg - 1) / wg;
  for (long long g0 = 0; g0 < groups;) {
    const long long g = std::min(groups - g0, max_x * max_y);
    const long long gx = std::min(g, max_x);
    const long long gy = (g + gx - 1) / gx;
    gl.Uniform1ui(loc_base, static_cast<GLuint>(g0 * wg));
    gl.DispatchCompute(static_cast<GLuint>(gx), static_cast<GLuint>(gy), 1);
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR)
      VFSD_THROW(BackendUnavailable, "vfsd (glsl): glDispatchCompute(", gx, ", ", gy, ", 1) failed with ",
                 gl_error_name(e), " (chunk ", times.chunks, ", ", count, " vertices, work group ", wg, ")");
    ++times.dispatches;
    g0 += gx * gy;
  }
}

void GlslDeformer::read_back(const SupportPathLines& lines) {
  const GlFunctions& gl = context_->gl();
  const Buffers& B = *buffers_;
  const size_t ns = lines.support.size(), vec4 = vec4_bytes();
  Stopwatch phase;
  std::vector<unsigned char> pos(ns * vec4);
  std::vector<unsigned> st(ns * 4);
  gl.BindBuffer(GL_COPY_READ_BUFFER, B.out_pos);
  gl.GetBufferSubData(GL_COPY_READ_BUFFER, 0, static_cast<GLsizeiptr>(pos.size()), pos.data());
  gl.BindBuffer(GL_COPY_READ_BUFFER, B.out_stats);
  gl.GetBufferSubData(GL_COPY_READ_BUFFER, 0, static_cast<GLsizeiptr>(st.size() * sizeof(unsigned)), st.data());
  gl.BindBuffer(GL_COPY_READ_BUFFER, 0);
  check_gl(gl, "vfsd (glsl): readback");
  timing_.readback = phase.elapsed_ms();

  for (size_t i = 0; i < ns; ++i) {
    double x[4];
    if (use_double_) {
      std::memcpy(x, pos.data() + i * vec4, sizeof x);
    } else {
      float f[4];
      std::memcpy(f, pos.data() + i * vec4, sizeof f);
      for (int c = 0; c < 4; ++c) x[c] = f[c];
    }
    const int v = lines.support[i];
    const unsigned status = st[4 * i + 3];
    const std::string failure = path_line_status_message(status, {x[3], v, x[0]}, lines.problem.integration);
    if (!failure.empty()) throw IntegrationFailure(failure);
    lines.positions.row(v) = frame_.to_world(Eigen::Vector3d(x[0], x[1], x[2])).transpose();
    lines.stats[i] = PathStats{static_cast<int>(st[4 * i]), static_cast<int>(st[4 * i + 1]),
                               static_cast<int>(st[4 * i + 2])};
    lines.violation[i] = path_line_band_violation(status) ? 1 : 0;
  }
}

JacobianNormals GlslDeformer::jacobian_normals(double amount) {
  require_deformable(front_.prepared(), amount);
  Stopwatch watch;
  jacobian_timing_ = {};
  jacobian_stats_ = {};
  jacobian_passes_ = 0;
  const Problem& P = front_.problem();
  const RigidMotion motion = P.motion.scaled(amount);
  const int n = P.rest.num_vertices();
  JacobianNormals out;
  out.gradients.assign(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
  const std::vector<int>& support = front_.support();
  if (!motion.is_identity()) {
    // H ∪ I: R_λ, O ∪ Fx: I (deformation_gradients, deform/jacobian_normals.cpp).
    const Eigen::Matrix3d R = motion.rotation_at(1.0);
    for (int v = 0; v < n; ++v) {
      const Region r = P.regions.labels[static_cast<std::size_t>(v)];
      if (r == Region::Handle || r == Region::InnerBand) out.gradients[static_cast<std::size_t>(v)] = R;
    }
    if (!support.empty()) {
      context_->make_current();
      const GlFunctions& gl = context_->gl();
      const MotionField mf = make_motion_field(P, motion);
      build_jacobian_program(field_kind_of(mf), motion_kind_of(motion));  // adds to jacobian_timing_.compile
      jacobian_timing_.upload = write_params(motion, mf);
      Buffers& B = *buffers_;
      const size_t ns = support.size(), vec4 = vec4_bytes();
      if (!B.out_grad) {
        gl.GenBuffers(1, &B.out_grad);
        gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, B.out_grad);
        gl.BufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(ns * 3 * vec4), nullptr, GL_STREAM_READ);
        gl.BindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
        check_gl(gl, "vfsd (glsl): gradient buffer allocation");
      }
      const auto read4 = [&](const std::vector<unsigned char>& buf, size_t slot, double* x) {
        if (use_double_) {
          std::memcpy(x, buf.data() + slot * vec4, 4 * sizeof(double));
        } else {
          float f[4];
          std::memcpy(f, buf.data() + slot * vec4, sizeof f);
          for (int c = 0; c < 4; ++c) x[c] = f[c];
        }
      };
      const DispatchTimes d = dispatch(ns, *jacobian_program_, true);
      jacobian_timing_.dispatch = d.wall;
      jacobian_passes_ = d.passes;

      Stopwatch phase;
      std::vector<unsigned char> pos(ns * vec4), grad(ns * 3 * vec4);
      std::vector<unsigned> st(ns * 4);
      gl.BindBuffer(GL_COPY_READ_BUFFER, B.out_pos);
      gl.GetBufferSubData(GL_COPY_READ_BUFFER, 0, static_cast<GLsizeiptr>(pos.size()), pos.data());
      gl.BindBuffer(GL_COPY_READ_BUFFER, B.out_stats);
      gl.GetBufferSubData(GL_COPY_READ_BUFFER, 0, static_cast<GLsizeiptr>(st.size() * sizeof(unsigned)), st.data());
      gl.BindBuffer(GL_COPY_READ_BUFFER, B.out_grad);
      gl.GetBufferSubData(GL_COPY_READ_BUFFER, 0, static_cast<GLsizeiptr>(grad.size()), grad.data());
      gl.BindBuffer(GL_COPY_READ_BUFFER, 0);
      check_gl(gl, "vfsd (glsl): gradient readback");
      const double c = gradient_scale();  // the state holds c·F, c = L/s as the shader's REAL
      std::vector<PathStats> stats(ns);
      std::vector<unsigned char> violation(ns, 0);
      for (size_t i = 0; i < ns; ++i) {
        stats[i] = PathStats{static_cast<int>(st[4 * i]), static_cast<int>(st[4 * i + 1]), static_cast<int>(st[4 * i + 2])};
        const int v = support[i];
        double x[4];
        read4(pos, i, x);
        const std::string failure = path_line_status_message(st[4 * i + 3], {x[3], v, x[0]}, P.integration);
        if (!failure.empty()) throw IntegrationFailure(failure);
        Eigen::Matrix3d& F = out.gradients[static_cast<std::size_t>(v)];
        for (int col = 0; col < 3; ++col) {
          read4(grad, 3 * i + static_cast<size_t>(col), x);
          F.col(col) = Eigen::Vector3d(x[0], x[1], x[2]) / c;
        }
      }
      jacobian_stats_ = reduce_path_stats(stats, violation);
      jacobian_timing_.readback = phase.elapsed_ms();
    }
  }
  Stopwatch transport;
  out.normals = transport_normals(out.gradients, vertex_normals(P.rest.V, P.rest.F));
  jacobian_timing_.transport = transport.elapsed_ms();
  // The compile of this call (0 once the variant exists) is set-up, not the per-amount cost.
  out.ms = watch.elapsed_ms() - jacobian_timing_.compile;
  return out;
}

std::unique_ptr<Deformer> make_glsl_deformer(bool preflight, const std::string& precision) {
  GlslSettings s;
  s.preflight = preflight;
  s.precision = precision;
  return std::make_unique<GlslDeformer>(s);
}

}  // namespace vfsd::gpu
