#pragma once
/// \file field_kernel.h
/// The velocity of DeformationField evaluated for kLanes path lines at once: segments in
/// structure-of-arrays form with their constants precomputed once per problem, the k = 2 distance and
/// its gradient without a square root per segment (d = (Σ|r_j|⁻²)^(−1/2), ∇d = d³ Σ r_j/|r_j|⁴), a
/// vectorisable sincos for the moving inner polygon, and the closed-form translation/rotation fields.
/// Lanes are independent: a lane's result does not depend on the other lanes, so results do not depend
/// on how path lines are grouped into lanes or threads. Compiled for AVX-512, AVX2 and baseline x86-64
/// with run-time dispatch (no machine-specific build flags).

#include <array>
#include <vector>

#include "field/deformation_field.h"
#include "field/segment_lanes_avx512.h"

namespace vfsd {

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
  /// Single-precision AVX-512 segment sums where they keep the accuracy (see FieldKernel), else Double.
  Fastest,
  /// Explicit AVX-512 in double precision when the CPU has it, else Portable.
  Double,
  /// The compiler-vectorised double loop (AVX-512/AVX2/baseline clones); the reference for parity tests.
  Portable,
};

/// The code a FieldKernel runs (see KernelPath).
enum class KernelCode { Portable, Avx512Double, Avx512Single };

/// "portable", "avx512-double" or "avx512-single" (for reports).
const char* kernel_code_name(KernelCode code);

class FieldKernel {
 public:
  /// Single precision (KernelPath::Fastest) is chosen when k = 2, the CPU has AVX-512 and both tube
  /// thresholds are at least kSingleMinThreshold × the polygon's extent E. Float copies are kept in units
  /// of E, so their range holds for any polygon size; positions round to about 6e-8·E, i.e. distances to
  /// about 1e-4 of the smallest allowed threshold. The velocity then differs from double by about 2e-7
  /// of the field's largest speed (field_kernel_test), and deformations stay within the 1e-5 × diagonal
  /// target (the reference error in Table 1 and path_line_batch_test check it).
  /// \throw InvalidInput when the field is not supported (see supports()).
  explicit FieldKernel(const DeformationField& field, KernelPath path = KernelPath::Fastest);

  static constexpr double kSingleMinThreshold = 1e-3;

  /// The code velocity() runs.
  KernelCode code() const { return code_; }

  /// The kernel covers translation and rotation fields with any k; the quadratic twist uses the scalar
  /// DeformationField path instead.
  static bool supports(const DeformationField& field);

  /// v(p_l, t_l) for every lane l; with the δ arrays also δ_i(p_l, t_l) and δ_o(p_l) from the same
  /// distance evaluation (the band check at t = 1).
  void velocity(const LanePoints& p, const LaneArray& t, LanePoints& v, LaneArray* delta_inner = nullptr,
                LaneArray* delta_outer = nullptr) const;

 private:
  struct Segments {
    // The portable loop: absolute points, s and 1/|s|².
    std::vector<double> px, py, pz, sx, sy, sz, inv_len2, tol2;
    // The explicit loops: points relative to the origin o (the first point), s, ŝ = s/|s|², tolerance²
    // (widened to float resolution in the float copy).
    std::vector<double> rpx, rpy, rpz, ux, uy, uz;
    std::vector<float> fpx, fpy, fpz, fsx, fsy, fsz, fux, fuy, fuz, ftol2;
    double ox = 0, oy = 0, oz = 0, extent = 0, unit = 1;  // unit: length unit of the float copies (extent)
    int n = 0;
  };
  static Segments pack(const PolygonDistance& poly);
  static detail::SegmentSoA<double> double_view(const Segments& s);
  static detail::SegmentSoA<float> single_view(const Segments& s);

  Segments inner_, outer_;
  int k_ = 2;
  KernelCode code_ = KernelCode::Portable;
  BlendParams params_;
  bool rotation_ = true;
  double cx_ = 0, cy_ = 0, cz_ = 0;  // field / rotation centre
  double ax_ = 0, ay_ = 0, az_ = 1;  // â (rotation) or d̂ (translation)
  double angle_ = 0;                 // θ (rotation)
  double ox_ = 0, oy_ = 0, oz_ = 0;  // D (translation)
  double magnitude_ = 0;             // θ or L
};

/// sin and cos of kLanes angles (|x| < 1e5; error below 2 ulp of 1), vectorisable. Exposed for tests.
void lane_sincos(const LaneArray& x, LaneArray& s, LaneArray& c);

}  // namespace vfsd
