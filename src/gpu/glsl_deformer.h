#pragma once
/// \file glsl_deformer.h
/// Implicit-boundary VFSD with the support path lines integrated by a GLSL compute shader
/// (shaders/vfsd.comp): the same field, moving inner boundary and DOPRI5 (tableau, FSAL, max-norm
/// error, controller, h0/h_max/h_min, step budget, last-step clipping) as VfsdDeformer, one support
/// vertex per invocation. H ∪ I (closed-form T_λ), O ∪ Fx (bit-identical), the pre-flight check, the
/// statistics and the normals are VfsdFront's, shared with VfsdDeformer; this file holds the GL work
/// (context, program, buffers, parameter block, dispatch, readback). Failures are decoded by
/// path_line_status.h into the wording of every integrator (path_line_failure).
///
/// Jacobian normals (docs/method.md §4i): jacobian_normals() integrates the variational equation
/// dF/dt = J_v F with each support path line in a second shader variant (JACOBIAN 1: state (x, c·F), the
/// analytic J_v from the Hessians of the segment distances, the same DOPRI5 / RK4 and error norm as
/// deform/flow_gradient.cpp) and transports the rest normals by n' ∝ F⁻ᵀ n on the host
/// (transport_normals, the CPU's own code); H ∪ I get R_λ, O ∪ Fx the identity, as on the CPU.
///
/// Passes: Mesa's llvmpipe stops every loop of a shader invocation, without an error, once all its loops
/// together have run 65,535 iterations (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS). A path line of more steps
/// than that budget allows used to end where the budget ran out, with status "ok": the cause of the
/// JACOBIAN variant's drift (every drifting path line had run exactly 182 steps) and of wrong plain path
/// lines at tight tolerances or many RK4 steps (until then guarded by a CPU fallback for the JACOBIAN
/// path lines that left the plain ones). Each dispatch now runs at most pass_attempts() steps per
/// path line, which saves its integrator state and continues in the next pass; a sentinel loop in the
/// shader detects a spent budget: that path line keeps its state from before the pass, the steps per pass
/// are halved for every path line, and the chunk is dispatched again (in pass 0, every path line of the
/// chunk starts over).
///
/// Dispatch respects the driver limits: a 2-D grid of at most GL_MAX_COMPUTE_WORK_GROUP_COUNT groups
/// in x (65535 on llvmpipe, where more is a silent no-op), several dispatches if even that is not
/// enough, glGetError after each dispatch, and SSBO ranges of at most
/// GL_MAX_SHADER_STORAGE_BLOCK_SIZE bytes (128 MiB on llvmpipe) per binding.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "deform/deformer.h"
#include "deform/jacobian_normals.h"
#include "deform/preflight.h"
#include "deform/problem.h"
#include "deform/vfsd_front.h"
#include "field/motion_fields.h"

namespace vfsd::gpu {

class GlContext;
class GlProgram;

struct GlslSettings {
  std::string precision = "float";  ///< "float" (the paper's choice) or "double" (needs fp64)
  std::string context;              ///< "osmesa", "egl" or "" / "auto" (then VFSD_GL decides)
  int work_group_size = 64;         ///< invocations per work group (1 ... driver limit)
  bool preflight = true;            ///< refuse motions during which the tubes touch (InvalidInput)
  bool compute_normals = true;      ///< recompute area-weighted vertex normals (CPU)
  /// Largest SSBO range bound at once, in bytes; 0 = GL_MAX_SHADER_STORAGE_BLOCK_SIZE. Lower it to
  /// force several chunks on a small mesh (tests).
  long long max_chunk_bytes = 0;
  /// Largest group count in x per dispatch; 0 = GL_MAX_COMPUTE_WORK_GROUP_COUNT[0]. Lower it to force
  /// a 2-D grid (tests).
  int max_groups_x = 0;
  /// Steps (accepted or rejected) of one path line per pass; 0 = half of llvmpipe's loop budget over the
  /// loop iterations of one step (pass_attempts()). Lower it to force many passes, raise it to make the
  /// sentinel find the budget spent (tests).
  int pass_steps = 0;

  /// \throw InvalidInput naming the field.
  void validate() const;
};

/// The coordinates the shader works in: x' = (x − origin)/scale, with the origin halfway between the
/// two polygons' barycentres and the scale the power of two at or above their extent. The CPU float
/// kernel moves each polygon to its own origin and extent for the same reason (field_kernel.cpp):
/// float resolves about 6e-8 of a coordinate's magnitude, so absolute coordinates of a shape far
/// from the origin (CGAL's dragon sits near z ≈ −937) would lose the digits that the distances to
/// the polygons need. Here the positions themselves live in float, so the whole problem (polygons,
/// centres, thresholds, offsets, atol, support positions) moves to one frame near both polygons; the
/// velocity becomes v(o + s·x', t)/s, which leaves the step sizes in t unchanged (docs/method.md §4h).
struct ShaderFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double scale = 1.0;
  static ShaderFrame of(const Boundaries& boundaries);
  Eigen::Vector3d to_local(const Eigen::Vector3d& x) const { return (x - origin) / scale; }
  Eigen::Vector3d to_world(const Eigen::Vector3d& x) const { return origin + scale * x; }
};

/// The time split of the last deform(), in milliseconds (wall clock; GL work is finished with glFinish).
struct GlslTiming {
  double upload = 0.0;        ///< parameter block (and, after prepare(), nothing else) to the GPU
  double dispatch = 0.0;      ///< all dispatches until glFinish returns
  double dispatch_gpu = 0.0;  ///< GPU time of the dispatches (GL_TIME_ELAPSED); 0 when unavailable or
                              ///< inconsistent with the wall clock (llvmpipe)
  double readback = 0.0;      ///< positions and statistics back to the host
  double normals = 0.0;       ///< CPU vertex normals
  double compile = 0.0;       ///< shader compile + link (in prepare())
  double rest_upload = 0.0;   ///< support rest positions (in prepare())
};

/// The time split of the last jacobian_normals(), in milliseconds (wall clock, glFinish'ed).
struct GlslJacobianTiming {
  double compile = 0.0;    ///< the JACOBIAN shader variant, compile + link (first call per motion kind only)
  double upload = 0.0;     ///< parameter block
  double dispatch = 0.0;   ///< all dispatches until glFinish returns
  double readback = 0.0;   ///< F, positions and statistics back to the host
  double transport = 0.0;  ///< rest vertex normals and n' ∝ F⁻ᵀ n on the host
};

class GlslDeformer final : public Deformer {
 public:
  /// Creates the GL context. \throw BackendUnavailable when no context can be created or double
  /// precision is asked for without GL_ARB_gpu_shader_fp64; InvalidInput for bad settings.
  explicit GlslDeformer(GlslSettings settings = {});
  ~GlslDeformer() override;

  std::string method() const override { return "vfsd"; }
  std::string backend() const override { return "glsl"; }
  /// Classifies nothing (the problem carries the regions): uploads the support rest positions and
  /// compiles the shader variant for the problem's motion.
  void prepare(std::shared_ptr<const Problem> problem) override;
  /// \throw InvalidInput when the pre-flight check fails; SolverFailure when a path line cannot be
  ///        integrated (same messages as the CPU deformer); BackendUnavailable on a GL error.
  DeformResult deform(double amount) override;

  /// The Jacobian normals of the prepared problem's vertices under amount λ, F of the support from the
  /// JACOBIAN shader variant (class comment). JacobianNormals::ms is the wall time of the call without the
  /// one-time compile of that variant (last_jacobian_timing().compile).
  /// \throw InvalidInput before prepare() or for a non-finite amount; IntegrationFailure (SolverFailure) when
  ///        a support path line cannot be integrated (path_line_failure's wording); BackendUnavailable on a
  ///        GL error.
  JacobianNormals jacobian_normals(double amount);
  std::optional<JacobianNormals> backend_jacobian_normals(double amount) override { return jacobian_normals(amount); }
  const GlslJacobianTiming& last_jacobian_timing() const { return jacobian_timing_; }
  /// The path-line statistics of the last jacobian_normals() (12-component state; zero without support).
  const IntegrationStats& last_jacobian_stats() const { return jacobian_stats_; }
  /// Passes of the last jacobian_normals()'s dispatch (last_passes()).
  int last_jacobian_passes() const { return jacobian_passes_; }

  std::vector<std::pair<std::string, std::string>> backend_info() const override;
  std::vector<std::pair<std::string, double>> timing_split_ms() const override;

  const GlslSettings& settings() const { return settings_; }
  std::string renderer() const;
  std::string gl_version() const;
  std::string context_description() const;
  const GlslTiming& last_timing() const { return timing_; }
  /// SSBO chunks, dispatches (glDispatchCompute calls) and passes of the last deform(). A pass runs every
  /// unfinished path line of one chunk (one or more dispatches, by the grid limit); a chunk takes more than
  /// one pass where a path line needs more steps than pass_attempts().
  int last_chunks() const { return chunks_; }
  int last_dispatches() const { return dispatches_; }
  int last_passes() const { return passes_; }
  /// The steps (accepted or rejected) one pass gives a path line at most: half of llvmpipe's loop budget
  /// (65,535 iterations of all loops of one invocation together) over the loop iterations of one step, i.e.
  /// 6 (DOPRI5) or 4 (RK4) right-hand sides of n_i + n_o segment iterations each, plus the step loop
  /// (class comment; docs/method.md §4h, "GLSL passes"). Halved when the shader's sentinel still finds the
  /// budget spent, and kept so for the prepared problem (every later deform() and jacobian_normals(), until
  /// the next prepare()).
  int pass_attempts() const { return pass_attempts_; }
  const PreflightReport& last_preflight() const { return front_.last_preflight(); }
  /// The shader's coordinate frame for the prepared problem.
  const ShaderFrame& frame() const { return frame_; }
  /// The GL context (tests use it to build programs directly).
  GlContext& context() { return *context_; }

 private:
  struct Buffers;
  /// Wall and GPU time and the counts of one dispatch().
  struct DispatchTimes {
    double wall = 0.0, gpu = 0.0;
    int chunks = 0, dispatches = 0, passes = 0;
  };
  void release_buffers();
  /// The shader variant for the kinds (and JACOBIAN 0/1), compiled; its compile time in `ms`.
  std::unique_ptr<GlProgram> compile_variant(int field_kind, int motion_kind, bool jacobian, double& ms) const;
  void build_program(int field_kind, int motion_kind);
  void build_jacobian_program(int field_kind, int motion_kind);
  /// c = L/s of the JACOBIAN state as the shader's REAL holds it (L the bbox diagonal, s the frame scale).
  double gradient_scale() const;
  /// Bytes of one vec4 of the shader's REAL.
  size_t vec4_bytes() const { return use_double_ ? 4 * sizeof(double) : 4 * sizeof(float); }

  /// The backend step of VfsdFront: the support path lines on the GPU, in four GL steps.
  void integrate_support(const SupportPathLines& lines);
  /// The program for the field and motion kind and the std140 parameter block (timing_.upload).
  void upload_params(const RigidMotion& motion, const MotionField& field);
  /// The std140 parameter block, uploaded and bound; returns its wall time.
  double write_params(const RigidMotion& motion, const MotionField& field);
  /// Support vertices per bound SSBO range (binding limit, offset alignment), for outputs of
  /// `vec4s_per_vertex` vec4s per vertex.
  size_t chunk_vertices(size_t vec4s_per_vertex = 1) const;
  /// Every chunk bound and dispatched with `program`, until glFinish; `gradients` also binds OutGrad.
  DispatchTimes dispatch(size_t support_count, const GlProgram& program, bool gradients);
  /// The dispatches of one bound chunk of `count` vertices.
  void dispatch_chunk(size_t count, const GlProgram& program, DispatchTimes& times);
  /// End points and statistics back into `lines`. \throw IntegrationFailure for a failed path line.
  void read_back(const SupportPathLines& lines);

  GlslSettings settings_;
  VfsdFront front_;
  bool use_double_ = false;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<GlProgram> program_;
  int program_key_ = -1;
  std::unique_ptr<GlProgram> jacobian_program_;  ///< the JACOBIAN variant, built on the first jacobian_normals()
  int jacobian_program_key_ = -1;
  GlslJacobianTiming jacobian_timing_;
  IntegrationStats jacobian_stats_;
  int jacobian_passes_ = 0;
  std::unique_ptr<Buffers> buffers_;
  int max_seg_ = 0;
  ShaderFrame frame_;
  GlslTiming timing_;
  int chunks_ = 0;
  int dispatches_ = 0;
  int passes_ = 0;
  int pass_attempts_ = 1;
};

/// The factory methods.cpp calls for `--method vfsd --backend glsl` and `vfsd-glsl`.
/// \param precision "float" or "double". \throw as GlslDeformer().
std::unique_ptr<Deformer> make_glsl_deformer(bool preflight, const std::string& precision = "float");

}  // namespace vfsd::gpu

namespace vfsd {
using gpu::make_glsl_deformer;
}  // namespace vfsd
