#include "deform/refined_vfsd_deformer.h"

#include "core/errors.h"
#include "core/timer.h"

namespace vfsd {

RefinedVfsdDeformer::RefinedVfsdDeformer(std::unique_ptr<Deformer> inner, std::optional<RefineSettings> settings,
                                         VfsdSettings vfsd, FoldFinder folds)
    : inner_(std::move(inner)), settings_(settings), vfsd_(vfsd), folds_(std::move(folds)) {
  VFSD_CHECK(inner_ != nullptr, "vfsd-refined: no inner deformer");
  if (settings_) settings_->validate();
}

void RefinedVfsdDeformer::prepare(std::shared_ptr<const Problem> problem) {
  VFSD_CHECK(problem != nullptr, "vfsd-refined: no problem given");
  Stopwatch watch;
  refined_.reset();
  const RefineSettings s = settings_ ? *settings_ : problem->refine.value_or(RefineSettings{});
  Refinement r = refine_problem(problem, s, vfsd_, folds_);
  report_ = r.report;
  inner_->prepare(r.problem);
  refined_ = std::move(r.problem);
  setup_ms_ = watch.elapsed_ms();
}

DeformResult RefinedVfsdDeformer::deform(double amount) {
  require_deformable(refined_ != nullptr, amount);
  return inner_->deform(amount);
}

}  // namespace vfsd
