#pragma once
/// \file vfsd_front.h
/// What every VFSD deformer does around the path-line integration (paper Sec. 3, docs/method.md §5), once for the
/// CPU and the GLSL backends: the support and rigid vertex lists and the tube radii per problem; per amount
/// the pre-flight check, the closed-form T_λ of H ∪ I, the statistics reduced in vertex order, the normals
/// and the final finiteness check. A backend supplies the one step that differs: integrating the support
/// path lines (IntegrateSupport). Composition: each deformer holds a VfsdFront.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deform/deformer.h"
#include "deform/integrator.h"
#include "deform/preflight.h"
#include "field/rigid_motion.h"
#include "mesh/normals_plan.h"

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
  /// \param central_supported the backend integrates the two stages of a central boundary
  ///        (docs/method.md §4j); otherwise prepare() refuses a problem with one.
  /// \param normals_threads threads of the normals (0: the current TBB arena's; the CPU backend passes
  ///        VfsdSettings::threads).
  VfsdFront(std::string who, bool preflight, bool compute_normals, bool central_supported = false,
            int normals_threads = 0);

  /// Regions' support and rigid (H ∪ I) lists and, with the pre-flight on, the tube radii.
  /// \throw InvalidInput for a null problem, or a central boundary the backend does not support or whose
  ///        stage problems were built on another mesh.
  void prepare(std::shared_ptr<const Problem> problem);
  bool prepared() const { return problem_ != nullptr; }

  /// positions = rest (O ∪ Fx, and everything for the identity, stay bit-identical); unless T_λ is the
  /// identity: pre-flight, T_λ on H ∪ I, `integrate` on S, statistics and band violations; then normals and
  /// require_finite_result. \pre prepared() and a finite amount (the deformer's require_deformable).
  /// With a central boundary (docs/method.md §4j): both stages' pre-flight, T_λ on H ∪ I, C on the central
  /// band, C ∘ (stage A's path lines) on S₁, stage B's path lines on S₂; `integrate` runs once per stage.
  /// \throw InvalidInput "pre-flight (amount λ): ..." when the tubes touch; SolverFailure "vfsd: ..." when a
  ///        path line fails; what `integrate` throws otherwise.
  DeformResult deform(double amount, const IntegrateSupport& integrate);

  const Problem& problem() const { return *problem_; }
  const std::vector<int>& support() const { return support_; }
  /// The pre-flight report of the last deform() that was not the identity.
  /// With a central boundary: the stage with the smaller margin.
  const PreflightReport& last_preflight() const { return preflight_; }
  /// {"central_boundary", "scenario" | "auto"}, {"central_fraction", α} for a problem with a central
  /// boundary (docs/design.md, report key backend_info); empty otherwise.
  std::vector<std::pair<std::string, std::string>> central_info() const;

 private:
  IntegrationStats integrate(const RigidMotion& motion, Positions& positions, const IntegrateSupport& integrate) const;
  IntegrationStats integrate_central(double amount, Positions& positions, const IntegrateSupport& integrate);

  std::string who_;
  bool preflight_on_;
  bool compute_normals_;
  bool central_supported_;
  int normals_threads_;
  std::optional<NormalsPlan> normals_plan_;  ///< the vertices with a face that changes shape
  Positions rest_normals_;                   ///< vertex normals of the rest mesh (with compute_normals)
  std::shared_ptr<const Problem> problem_;
  std::vector<int> support_;
  std::vector<int> rigid_;
  TubeRadii radii_;  ///< of the problem's tubes, for the per-amount pre-flight check
  PreflightReport preflight_;
};

/// The statistics of the support path lines, reduced in vertex order (independent of the thread count).
IntegrationStats reduce_path_stats(const std::vector<PathStats>& stats, const std::vector<unsigned char>& violation);

}  // namespace vfsd
