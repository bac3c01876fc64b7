#pragma once
/// \file vfsd_front.h
/// What every VFSD deformer does around the path-line integration (paper Sec. 3, docs/method.md §5), once for the
/// CPU and the GLSL backends: the support and rigid vertex lists and the tube radii per problem; per amount
/// the pre-flight check, the closed-form T_λ of H ∪ I, the statistics reduced in vertex order, the normals
/// and the final finiteness check. A backend supplies the one step that differs: integrating the support
/// path lines (IntegrateSupport). Composition: each deformer holds a VfsdFront.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "deform/deformer.h"
#include "deform/integrator.h"
#include "deform/preflight.h"
#include "field/rigid_motion.h"

namespace vfsd {

/// The backend's task for one amount: integrate the path line of every support vertex from t = 0 to 1.
struct SupportPathLines {
  const Problem& problem;
  const RigidMotion& motion;                ///< T_λ = problem.motion scaled by λ (not the identity)
  const std::vector<int>& support;          ///< the support vertices, in vertex order
  Positions& positions;                     ///< write the end point of support[i] into row support[i]
  std::vector<PathStats>& stats;            ///< per path line i (sized like support)
  std::vector<unsigned char>& violation;    ///< 1 where support[i] ends inside a tube at t = 1 (sized like support)
};

class VfsdFront {
 public:
  /// The backend step. \throw IntegrationFailure (reported as SolverFailure "vfsd: ..."), or any typed error.
  using IntegrateSupport = std::function<void(const SupportPathLines&)>;

  /// \param who names the deformer in messages ("vfsd", "vfsd (glsl)").
  /// \param preflight refuse motions during which the tubes touch (the radii are cached in prepare()).
  /// \param compute_normals recompute area-weighted vertex normals after each deformation.
  VfsdFront(std::string who, bool preflight, bool compute_normals);

  /// Regions' support and rigid (H ∪ I) lists and, with the pre-flight on, the tube radii.
  /// \throw InvalidInput for a null problem.
  void prepare(std::shared_ptr<const Problem> problem);
  bool prepared() const { return problem_ != nullptr; }

  /// positions = rest (O ∪ Fx, and everything for the identity, stay bit-identical); unless T_λ is the
  /// identity: pre-flight, T_λ on H ∪ I, `integrate` on S, statistics and band violations; then normals and
  /// require_finite_result. \pre prepared() and a finite amount (the deformer's require_deformable).
  /// \throw InvalidInput "pre-flight (amount λ): ..." when the tubes touch; SolverFailure "vfsd: ..." when a
  ///        path line fails; what `integrate` throws otherwise.
  DeformResult deform(double amount, const IntegrateSupport& integrate);

  const Problem& problem() const { return *problem_; }
  const std::vector<int>& support() const { return support_; }
  /// The pre-flight report of the last deform() that was not the identity.
  const PreflightReport& last_preflight() const { return preflight_; }

 private:
  IntegrationStats integrate(const RigidMotion& motion, Positions& positions, const IntegrateSupport& integrate) const;

  std::string who_;
  bool preflight_on_;
  bool compute_normals_;
  std::shared_ptr<const Problem> problem_;
  std::vector<int> support_;
  std::vector<int> rigid_;
  TubeRadii radii_;  ///< of the problem's tubes, for the per-amount pre-flight check
  PreflightReport preflight_;
};

/// The statistics of the support path lines, reduced in vertex order (independent of the thread count).
IntegrationStats reduce_path_stats(const std::vector<PathStats>& stats, const std::vector<unsigned char>& violation);

}  // namespace vfsd
