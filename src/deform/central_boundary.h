#pragma once
/// \file central_boundary.h
/// A third, central boundary between the inner and the outer one (the paper's future work for boundaries
/// that come close; docs/method.md §4j). The blend is split into two stages, each the paper's own
/// construction: stage A blends the inner tube against the central tube, stage B the central tube against
/// the outer one. The central polygon moves with C = T_α (the fraction α of the motion), the inner one with
/// T = C ∘ A, A = T_{1−α}. Per vertex: H ∪ I move by T, the stage-A support S₁ by C_1 ∘ φ_A (the paper's flow
/// of A with the central polygon at rest, carried by C), the central band by C, the stage-B support S₂ by
/// φ_B, O ∪ Fx stay. Each stage has its own pre-flight, so a motion whose inner and outer tubes would touch
/// can proceed when both stages' tubes stay apart.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deform/preflight.h"
#include "deform/problem.h"
#include "field/central_field.h"

namespace vfsd {

/// The central boundary as given.
struct CentralBoundary {
  std::vector<Eigen::Vector3d> points;  ///< ≥ 3 points, closed polygon
  double threshold = 0.0;               ///< t_c > 0
  double weight = 1.0;                  ///< ω_c > 0 (stage A's outer weight and stage B's inner weight)
  std::optional<double> fraction;       ///< α ∈ (0, 1); unset: choose_central_fraction
  std::string placement = "scenario";   ///< "scenario" or "auto" (report key backend_info.central_boundary)
};

/// The two stage problems of a problem with a central boundary (Problem::central).
struct CentralStages {
  CentralBoundary boundary;
  std::shared_ptr<const Problem> inner_stage;  ///< inner → central: H, I, S₁, central band (its O), rest (its Fx)
  std::shared_ptr<const Problem> outer_stage;  ///< central → outer: H ∪ I ∪ S₁ (its H), central band (its I), S₂, O, Fx
  std::vector<int> central_band;               ///< vertices in the central tube, ascending
  TubeRadii inner_radii;                       ///< tube radii of stage A (inner, central)
  TubeRadii outer_radii;                       ///< tube radii of stage B (central, outer)
  double fraction = 0.5;                       ///< α in use: the given one or the chosen one
  bool fraction_chosen = false;                ///< α was chosen by choose_central_fraction
};

/// Stage motions at amount λ: A = T_{λ(1−α)} (inner relative to central), C = T_{λα} (central).
RigidMotion central_stage_inner_motion(const Problem& problem, double amount);
RigidMotion central_motion(const Problem& problem, double amount);

/// Both stages' pre-flight at amount λ. `ok` when both pass; `message` names the failing stage(s).
struct CentralPreflight {
  PreflightReport inner_stage;  ///< inner tube against the central tube under A
  PreflightReport outer_stage;  ///< central tube against the outer tube under C
  bool ok = true;
  std::string message;
};
CentralPreflight preflight_central(const CentralStages& stages, const RigidMotion& full_motion, double amount);

/// α ∈ {1/20, …, 19/20} maximising the smaller of both stages' pre-flight margins (min gap − radii) at λ = 1.
double choose_central_fraction(const CentralStages& stages, const RigidMotion& full_motion);

/// Builds both stage problems for `problem` (its regions from inner and outer) and checks that the central
/// band lies in its support and splits it into S₁ ∪ central band ∪ S₂ (docs/method.md §4j), then fixes α.
/// \throw InvalidInput "central boundary: ..." naming the vertex or the stage's classification error; for
///        the quadratic twist (its field is normalised on the inner polygon, which the stages do not share).
std::shared_ptr<const CentralStages> make_central_stages(const Problem& problem, CentralBoundary central);

/// The world-coordinate field of both stages at amount λ (CentralField), for the reference and the tests.
CentralField make_central_field(const Problem& problem, double amount);

/// The side whose formula moves vertex v: Inner for S₁ and the central band, Outer for S₂ (support only).
CentralSide central_side(const CentralStages& stages, int vertex);

}  // namespace vfsd
