#pragma once
/// \file field_kernel.h
/// The velocity of DeformationField evaluated for kLanes path lines at once: segments packed once per
/// problem with their constants (arrays for the portable loop, records for the SIMD loops), the k = 2 distance and
/// its gradient without a square root per segment (d = (Σ|r_j|⁻²)^(−1/2), ∇d = d³ Σ r_j/|r_j|⁴), a
/// vectorisable sincos for the moving inner polygon, and the closed-form translation/rotation fields.
/// Lanes are independent: a lane's result does not depend on the other lanes, so results do not depend
/// on how path lines are grouped into lanes or threads. Compiled for AVX-512, AVX2 and baseline x86-64
/// with run-time dispatch (no machine-specific build flags).

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "field/deformation_field.h"

namespace vfsd {

namespace detail {
struct KernelState;  // field_kernel.cpp
}

/// Path lines per batch: two AVX-512 vectors, so every step of the evaluation has two independent
/// dependency chains (one 8-lane vector leaves the evaluation latency-bound; measured in issue 8).
constexpr int kLanes = 16;

/// kLanes values of one quantity, aligned for vector loads.
struct alignas(64) LaneArray {
  std::array<double, kLanes> v{};
  double& operator[](int i) { return v[i]; }
  double operator[](int i) const { return v[i]; }
};

struct LanePoints {
  LaneArray x, y, z;
};

/// Which code evaluates the k = 2 segment loop (the other k always use the portable loop).
enum class KernelPath {
  /// Single-precision SIMD segment sums where they keep the accuracy (see FieldKernel), else Double.
  Fastest,
  /// The SIMD segment loop in double precision.
  Double,
  /// The compiler-vectorised double loop (AVX-512/AVX2/baseline clones); the reference for parity tests.
  Portable,
};

/// The code a FieldKernel runs (see KernelPath): the Highway segment loop (segment_lanes_simd.h) on the
/// dispatched target, the hand-written AVX-512 loop (segment_lanes_avx512.h), or the portable loop.
enum class KernelCode { Portable, SimdDouble, SimdSingle, Avx512Double, Avx512Single };

/// The SIMD target name that selects the hand-written AVX-512 loop instead of Highway's (FieldKernel).
inline constexpr std::string_view kAvx512IntrinsicsTarget = "avx512-intrinsics";

class FieldKernel {
 public:
  /// The segment loop of k = 2 runs on a SIMD target (issue 21): `simd_target` names one (a Highway
  /// target this CPU runs, see field_kernel_simd_targets(), or kAvx512IntrinsicsTarget); empty takes
  /// the best one the CPU runs under the VFSD_SIMD_TARGET cap (simd_target.h).
  /// Single precision (KernelPath::Fastest) is chosen when k = 2 and both tube
  /// thresholds are at least kSingleMinThreshold × the polygon's extent E. Float copies are kept in units
  /// of E, so their range holds for any polygon size; positions round to about 6e-8·E, i.e. distances to
  /// about 1e-4 of the smallest allowed threshold. The velocity then differs from double by about 2e-7
  /// of the field's largest speed (field_kernel_test), and deformations stay within the 1e-5 × diagonal
  /// target (the reference error in Table 1 and lane_driver_test check it).
  /// \throw InvalidInput when the field is not supported (see supports()).
  /// \throw InvalidInput also when `simd_target` (or VFSD_SIMD_TARGET) names no target that runs here.
  explicit FieldKernel(const DeformationField& field, KernelPath path = KernelPath::Fastest,
                       std::string_view simd_target = {});

  static constexpr double kSingleMinThreshold = 1e-3;

  /// The code velocity() runs.
  KernelCode code() const { return code_; }

  /// The code by name, for reports (backend_info.kernel): "<target>-single" or "<target>-double" with
  /// the Highway target's lower-case name ("avx3" is AVX-512, "avx2", "sse4", "emu128", "neon", "sve",
  /// ...), "avx512-intrinsics-single"/"-double" for the hand-written loop, or "portable".
  const std::string& code_name() const { return code_name_; }

  /// The kernel covers translation and rotation fields with any k; the quadratic twist uses the scalar
  /// DeformationField path instead.
  static bool supports(const DeformationField& field);

  /// v(p_l, t_l) for every lane l; with the δ arrays also δ_i(p_l, t_l) and δ_o(p_l) from the same
  /// distance evaluation (the band check at t = 1).
  void velocity(const LanePoints& p, const LaneArray& t, LanePoints& v, LaneArray* delta_inner = nullptr,
                LaneArray* delta_outer = nullptr) const;

 private:
  // Segment arrays, motion and the pointers into them the lane code reads, built once per problem and
  // shared by copies (immutable), so an evaluation only passes one pointer.
  std::shared_ptr<const detail::KernelState> state_;
  KernelCode code_ = KernelCode::Portable;
  std::string code_name_ = "portable";
};

/// Names of the SIMD targets of the k = 2 segment loop that this CPU runs, best first (Highway's
/// lower-case names, e.g. {"avx3", "avx2", "sse4", "emu128"} on an AVX-512 x86-64), ignoring
/// VFSD_SIMD_TARGET (segment_lanes_simd.cpp).
std::vector<std::string> field_kernel_simd_targets();

/// sin and cos of kLanes angles (|x| < 1e5; error below 2 ulp of 1), vectorisable. Exposed for tests.
void lane_sincos(const LaneArray& x, LaneArray& s, LaneArray& c);

}  // namespace vfsd
