#include "baselines/rigid_handle_deformer.h"

#include <utility>

#include "baselines/constraint_split.h"
#include "core/errors.h"
#include "core/timer.h"

namespace vfsd {

RigidHandleDeformer::RigidHandleDeformer(RigidHandleSettings settings) : settings_(settings) { settings_.validate(); }

void RigidHandleDeformer::prepare(std::shared_ptr<const Problem> problem) {
  const int n = require_labelled_problem(problem.get(), method());
  Stopwatch watch;
  split_ = {};
  for (int v = 0; v < n; ++v)
    if (problem->regions.is_rigid(v)) split_.rigid.push_back(v);
  problem_ = std::move(problem);
  setup_ms_ = watch.elapsed_ms();
}

DeformResult RigidHandleDeformer::deform(double amount) {
  require_deformable(problem_ != nullptr, amount);
  DeformResult result;
  Stopwatch watch;
  result.positions = constrained_positions(*problem_, split_, amount);
  result.deform_ms = watch.elapsed_ms();
  finish_result(result, *problem_, settings_.compute_normals, method());
  return result;
}

}  // namespace vfsd
