#pragma once
/// \file kelvinlet_deformer.h
/// The sculpting-brush peers (`kelvinlet`, `kelvinlet-brush`): the problem's handle motion applied by the
/// regularized Kelvinlets of de Goes & James 2017 (baselines/kelvinlet.h), ν = ½ so every brush is
/// divergence-free, in several small steps (docs/baselines.md §1(d)). Two modes:
///
/// KelvinletMode::Anchored (`kelvinlet`, the default): one grab Kelvinlet at every point of the inner
/// polygon (moving with the handle) and of the outer polygon (fixed), with ε = radius_scale × that
/// polygon's mean segment length; at each step the forces are solved (one dense 3m×3m system, m polygon
/// points) so that the inner points move by T_{t_{k+1}} ∘ T_{t_k}⁻¹ and the outer points stay. A sum of ν = ½
/// Kelvinlets is still divergence-free, and both boundaries are met at their points.
///
/// KelvinletMode::Brush (`kelvinlet-brush`, the sculpting tool as users drive it): one grab + twist brush
/// at the inner polygon's barycentre c. The brush sits at the inner polygon's barycentre c and moves with the handle. Step k of N covers the
/// amounts t_k = λk/N → t_{k+1}: its centre is T_{t_k}(c), the grab moves the centre by
/// Δ_k = T_{t_{k+1}}(c) − T_{t_k}(c) and the twist turns it by ω_k = (t_{k+1} − t_k) θ â (rotations; zero for
/// translations), so the brush is re-evaluated at the current handle state each step. Radii from the
/// polygons: ε1 = radius_scale × the inner polygon's RMS radius about c (the brush grabs the handle's
/// cross-section); with two scales ε2 = max(distance from c to the outer polygon, 2 ε1), so the bi-scale
/// brush u_ε1 − u_ε2 decays as 1/r³ beyond the outer polygon.
///
/// The problem's contract (docs/baselines.md §1): the support S follows the brushes; H ∪ I are put on
/// T_λ(x) and O ∪ Fx stay at rest, bit-identical. A Kelvinlet brush cannot honour the two boundaries by
/// itself (it is a smooth bump, neither rigid over the handle nor zero at the outer polygon), so the
/// surface has seams where the contract overrides it; their size is reported in backend_info():
/// `kelvinlet_gap_inner` (largest |brush(x) − T_λ(x)| over the inner band I) and `kelvinlet_drift_outer`
/// (largest |brush(x) − x| over the outer band O), both relative to the bounding-box diagonal.
///
/// It is a map of all of space, but registered as MethodKind::SurfaceSolve: that kind's SpaceDeformation
/// metrics (reference_error, the space-map field distortion) sample VFSD's flow, not this one.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "deform/deformer.h"

namespace vfsd {

enum class KelvinletMode { Anchored, Brush };

struct KelvinletSettings {
  KelvinletMode mode = KelvinletMode::Anchored;  ///< see the file comment. Default Anchored.
  int steps = 32;              ///< sub-steps per unit amount: ⌈steps·|λ|⌉ steps (at least 1). Default 32.
  double poisson_ratio = 0.5;  ///< ν ∈ [0, 0.5]; ½ makes every brush divergence-free. Default 0.5.
  /// Brush: ε1 = radius_scale × inner polygon RMS radius; Anchored: ε = radius_scale × the polygon's mean
  /// segment length. > 0. Default 1.
  double radius_scale = 1.0;
  int scales = 2;              ///< Brush: 1 single-scale, 2 bi-scale u_ε1 − u_ε2. Default 2.
  /// The twist part of a step moves each point on its sphere about the centre by the angle s(|r|)|ω|
  /// (the twist field's exact flow, which keeps |r|); false adds the displacement s ω × r as the paper's
  /// brush does, which inflates by √(1 + s²|ω|²|r|²) per step. Default true.
  bool exact_twist = true;
  int threads = 0;              ///< TBB worker threads (0 = all). Default 0.
  bool compute_normals = true;  ///< recompute vertex normals of the deformed mesh. Default true.
  /// \throw InvalidInput naming the field.
  void validate() const;
};

class KelvinletDeformer final : public Deformer {
 public:
  explicit KelvinletDeformer(KelvinletSettings settings = {});
  std::string method() const override {
    return settings_.mode == KelvinletMode::Anchored ? "kelvinlet" : "kelvinlet-brush";
  }
  /// Collects the regions and the brush geometry (centre, ε1, ε2). Timed in setup_ms().
  /// \throw InvalidInput (naming the method) for a null problem, a label count other than the vertex
  ///        count or a degenerate inner polygon (zero radius).
  void prepare(std::shared_ptr<const Problem> problem) override;
  /// S by the brushes, H ∪ I at T_λ(x), O ∪ Fx bit-identical to rest.
  /// \throw InvalidInput before prepare() or for a non-finite amount; SolverFailure for a non-finite position.
  DeformResult deform(double amount) override;
  /// kelvinlet_eps1, kelvinlet_eps2, kelvinlet_steps, kelvinlet_twist and the seam sizes of the last deform().
  std::vector<std::pair<std::string, std::string>> backend_info() const override;

  double epsilon1() const { return eps1_; }
  double epsilon2() const { return eps2_; }
  const Eigen::Vector3d& centre() const { return centre_; }
  double gap_inner() const { return gap_inner_; }      ///< of the last deform(), × diagonal
  double drift_outer() const { return drift_outer_; }  ///< of the last deform(), × diagonal

  /// Where the brushes alone take the rest point x at amount λ (no region override): the map of space.
  Eigen::Vector3d brush_map(const Eigen::Vector3d& x, double amount) const;

 private:
  struct Step {
    Eigen::Vector3d centre, delta, omega;  // Brush
    std::vector<Eigen::Vector3d> anchors, forces;  // Anchored (ε per anchor in anchor_eps_)
  };
  Step anchored_step(const RigidMotion& from, const RigidMotion& to) const;
  std::vector<Step> steps_for(double amount) const;
  Eigen::Vector3d advance(Eigen::Vector3d p, const std::vector<Step>& steps) const;

  KelvinletSettings settings_;
  std::shared_ptr<const Problem> problem_;
  std::vector<int> support_, inner_band_, outer_band_, rigid_;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double eps1_ = 0.0, eps2_ = 0.0;
  double a_ = 0.0, b_ = 0.0;  // KelvinletMaterial
  std::vector<Eigen::Vector3d> anchor_rest_;  // inner polygon points, then outer
  std::vector<double> anchor_eps_;
  int inner_anchors_ = 0;
  int last_steps_ = 0;
  double anchor_residual_ = 0.0;  // largest relative residual of the last deform()'s force solves
  double gap_inner_ = 0.0, drift_outer_ = 0.0;
};

}  // namespace vfsd
