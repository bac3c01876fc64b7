#pragma once
/// \file problem.h
/// One deformation problem, shared by every method so all are compared on identical regions:
/// H ∪ I move rigidly by the motion, O ∪ Fx stay, S is what each method computes (docs/design.md).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deform/integrator.h"
#include "deform/refine_settings.h"
#include "deform/regions.h"
#include "field/blend.h"
#include "field/polygon_distance.h"
#include "field/rigid_motion.h"
#include "mesh/mesh.h"

namespace vfsd {

struct CentralStages;  // deform/central_boundary.h

/// The two implicit boundaries.
struct Boundaries {
  PolygonDistance inner;   ///< inner polygon around the handle (moves with T_t)
  PolygonDistance outer;   ///< outer polygon around the support (fixed)
  BlendParams params;      ///< thresholds and weights
};

struct Problem {
  std::string name;                              ///< scenario name
  Mesh rest;                                     ///< rest mesh
  std::vector<std::vector<int>> adjacency;       ///< vertex one-rings of `rest`
  double bbox_diagonal = 0.0;                    ///< of the rest mesh
  Boundaries boundaries;
  Regions regions;
  RigidMotion motion;                            ///< the full motion (amount 1)
  bool quadratic_twist = false;                  ///< support vertices follow the quadratic twist field
  IntegratorSettings integration;                ///< atol already in mesh units
  /// The scenario's "refine" block, if any: `vfsd deform` then refines (deform/refinement.h), and
  /// vfsd-refined uses it unless given settings of its own.
  std::optional<RefineSettings> refine;
  /// A third, central boundary between inner and outer (docs/method.md §4j), or null: the two stage
  /// problems the vfsd method integrates (make_central_stages). The regions above stay those of inner
  /// and outer, so every other method sees the same H, I, S, O, Fx.
  std::shared_ptr<const CentralStages> central;
  /// A refined problem (deform/refinement.h): face_origin[f] is the face of the unrefined rest mesh that
  /// face f of `rest` lies in, and origin_faces are those unrefined faces (over the first rows of rest.V,
  /// whose vertices keep their indices). Both empty for an unrefined problem. The self-intersection count
  /// and the fold attribution compare faces through them, so that a refined and an unrefined run count
  /// alike (metrics/self_intersections.h).
  std::vector<int> face_origin;
  Faces origin_faces;

  /// Target of a vertex under amount λ: T_λ(x) for H ∪ I, x for O ∪ Fx (what constraint-based
  /// methods impose on their boundary vertices).
  Eigen::Vector3d rigid_target(int v, double amount) const { return motion.scaled(amount).apply(rest.V.row(v).transpose()); }
};

/// Builds a problem: adjacency, bbox diagonal and the region classification.
/// \param integration tolerance relative to the bbox diagonal is converted by the caller.
/// \throw InvalidInput from classify_regions.
std::shared_ptr<Problem> make_problem(std::string name, Mesh rest, Boundaries boundaries,
                                      const Eigen::Vector3d& knob, RigidMotion motion,
                                      IntegratorSettings integration, bool quadratic_twist = false);

}  // namespace vfsd
