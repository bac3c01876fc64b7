#pragma once
/// \file vfsd_deformer.h
/// The CPU implementation of implicit-boundary VFSD (paper Sec. 3, docs/method.md §5): H ∪ I move by T_λ in
/// closed form, every support vertex follows its path line through the blended divergence-free field,
/// O ∪ Fx stay bit-identical (VfsdFront, shared with the GLSL backend). Parallel over support vertices
/// with TBB; the result does not depend on the thread count (vertices are independent, statistics are
/// reduced in vertex order).

#include "deform/deformer.h"
#include "deform/preflight.h"
#include "deform/vfsd_front.h"
#include "field/field_kernel.h"

namespace vfsd {

struct VfsdSettings {
  int threads = 0;              ///< worker threads; 0 = all hardware threads
  bool preflight = true;        ///< refuse motions during which the tubes touch (InvalidInput)
  bool compute_normals = true;  ///< recompute area-weighted vertex normals after deformation
  /// Integrate DOPRI5 path lines kLanes at a time through the vectorised FieldKernel (translation and
  /// rotation fields); false, RK4 and the quadratic twist use the scalar DeformationField path.
  bool vectorized = true;
  /// Code of the vectorised kernel: Fastest sums the segment distances in single precision on the
  /// dispatched SIMD target where that keeps the accuracy (FieldKernel), Double and Portable stay in
  /// double precision.
  KernelPath kernel = KernelPath::Fastest;
};

/// The tightest scenario tolerance (atol / bbox diagonal) at which KernelPath::Fastest may still sum in
/// single precision; tighter tolerances run the double code. The float velocity's rounding enters
/// DOPRI5's error estimate: on the 90° cylinder bend, accepted steps per path line grow 17.3 → 29.9 from
/// tolerance 1e-9 to 1e-10 (×1.58 is the fifth-order rate), then 29.9 → 108 at 1e-11 and 843 at 1e-12,
/// and at 1e-13 path lines exceed max_steps (docs/method.md §4h).
inline constexpr double kSingleMinTolerance = 1e-10;

/// Whether `P`'s DOPRI5 tolerance is below kSingleMinTolerance (float path lines cannot resolve it):
/// the CPU kernel then runs in double, the GLSL float backend refuses.
inline bool tolerance_below_float_reach(const Problem& P) {
  return P.integration.method == Integrator::Dopri5 && P.integration.atol < kSingleMinTolerance * P.bbox_diagonal;
}

class VfsdDeformer final : public Deformer {
 public:
  explicit VfsdDeformer(VfsdSettings settings = {});
  std::string method() const override { return "vfsd"; }
  void prepare(std::shared_ptr<const Problem> problem) override;
  /// \throw InvalidInput when the pre-flight check fails for this amount (message says where and
  ///        when); SolverFailure when a path line cannot be integrated.
  DeformResult deform(double amount) override;
  /// The pre-flight report of the last deform().
  const PreflightReport& last_preflight() const { return front_.last_preflight(); }
  /// {"kernel", "<target>-single" | "<target>-double" | "portable" | "scalar"}: the code the last deform() ran
  /// (FieldKernel::code_name(); target: the dispatched SIMD target, e.g. avx3 = AVX-512, avx2)
  /// ("scalar": DeformationField per vertex, for RK4, the quadratic twist or vectorized = false); empty
  /// before the first deform() and after an identity motion (nothing is integrated). With a central boundary
  /// also {"central_boundary", "scenario" | "auto"} and {"central_fraction", "α (chosen)" | "α (given)"}
  /// (docs/method.md §4j).
  std::vector<std::pair<std::string, std::string>> backend_info() const override;

 private:
  /// The backend step of VfsdFront: the support path lines, kLanes at a time (lane driver) or one by one.
  void integrate_support(const SupportPathLines& lines);

  VfsdSettings settings_;
  VfsdFront front_;
  std::string kernel_code_;  ///< of the last deform(); empty before the first
};

/// The support path-line step of VfsdDeformer for any start points: integrates the rows `rows` of `starts`
/// from t = 0 to 1 under `motion` (P's field, integrator and quadratic-twist choice) and writes the end
/// points into the same rows of `out`; stats[i] and violation[i] (ends inside a tube) indexed like `rows`.
/// A path line's end depends only on its start point (lane_driver.h), so a point integrated here ends
/// where VfsdDeformer puts a support vertex at that rest position (the refinement relies on it).
/// Returns the kernel code ("avx512-single", ..., "scalar"). 	hrow IntegrationFailure as the deformer.
std::string integrate_vfsd_path_lines(const Problem& P, const RigidMotion& motion, const Positions& starts,
                                      const std::vector<int>& rows, Positions& out, std::vector<PathStats>& stats,
                                      std::vector<unsigned char>& violation, const VfsdSettings& settings);

}  // namespace vfsd
