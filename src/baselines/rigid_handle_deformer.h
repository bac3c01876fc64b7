#pragma once
/// \file rigid_handle_deformer.h
/// The floor of the comparison (`rigid-handle`): H ∪ I move rigidly by T_λ, every other vertex (the
/// support S, O and Fx) stays at rest. It is what "doing nothing" on the support costs: the mesh tears
/// between the inner band and the support, so any method's distortion, volume and self-intersection
/// numbers can be read against it. Nothing is solved, so any problem with valid labels suits it.
///
/// It is also the example of how a method is added: this header and its source, a test
/// (tests/baselines/rigid_handle_deformer_test.cpp) and one entry in src/methods/method_registry.cpp.

#include <memory>
#include <string>

#include "baselines/constraint_split.h"
#include "deform/deformer.h"

namespace vfsd {

struct RigidHandleSettings {
  bool compute_normals = true;  ///< recompute vertex normals of the deformed mesh. Default true.
  void validate() const {}
};

class RigidHandleDeformer final : public Deformer {
 public:
  explicit RigidHandleDeformer(RigidHandleSettings settings = {});
  std::string method() const override { return "rigid-handle"; }
  /// Collects H ∪ I. Timed in setup_ms().
  /// \throw InvalidInput (naming the method) for a null problem or a label count other than the vertex count.
  void prepare(std::shared_ptr<const Problem> problem) override;
  /// H ∪ I at T_λ(x) (the same expression every baseline imposes), S ∪ O ∪ Fx bit-identical to rest.
  /// \throw InvalidInput before prepare() or for a non-finite amount; SolverFailure for a non-finite position.
  DeformResult deform(double amount) override;

 private:
  RigidHandleSettings settings_;
  std::shared_ptr<const Problem> problem_;
  ConstraintSplit split_;  ///< only `rigid` is filled: nothing is free, the rest stays
};

}  // namespace vfsd
