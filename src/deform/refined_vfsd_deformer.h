#pragma once
/// \file refined_vfsd_deformer.h
/// VFSD with flow-adaptive refinement (method "vfsd-refined", `vfsd deform --refine`): prepare() refines
/// the problem for its full motion (deform/refinement.h) and prepares the inner VFSD deformer (CPU or
/// GLSL) on the refined problem; deform(λ) deforms the refined mesh for any amount, so results index the
/// refined rest mesh (result_problem()). The refinement time is part of setup_ms().

#include <memory>
#include <optional>

#include "deform/deformer.h"
#include "deform/refinement.h"

namespace vfsd {

class RefinedVfsdDeformer final : public Deformer {
 public:
  /// \param inner the VFSD deformer that deforms the refined problem (not null).
  /// \param settings the refinement settings; std::nullopt: the problem's own ("refine" in the
  ///        scenario), else RefineSettings defaults.
  /// \param vfsd the CPU settings of the refinement's own integration (threads, kernel).
  /// \param folds the fold criterion's finder (refinement.h); empty: that criterion is off.
  RefinedVfsdDeformer(std::unique_ptr<Deformer> inner, std::optional<RefineSettings> settings, VfsdSettings vfsd,
                      FoldFinder folds = {});
  std::string method() const override { return "vfsd-refined"; }
  std::string backend() const override { return inner_->backend(); }
  /// \throw InvalidInput for invalid settings or a pre-flight refusal at λ = 1; SolverFailure as the deformer.
  void prepare(std::shared_ptr<const Problem> problem) override;
  DeformResult deform(double amount) override;
  std::vector<std::pair<std::string, std::string>> backend_info() const override { return inner_->backend_info(); }
  std::vector<std::pair<std::string, double>> timing_split_ms() const override { return inner_->timing_split_ms(); }
  std::shared_ptr<const Problem> result_problem() const override { return refined_; }
  const RefineReport* refinement() const override { return refined_ ? &report_ : nullptr; }

 private:
  std::unique_ptr<Deformer> inner_;
  std::optional<RefineSettings> settings_;
  VfsdSettings vfsd_;
  FoldFinder folds_;
  std::shared_ptr<const Problem> refined_;
  RefineReport report_;
};

}  // namespace vfsd
