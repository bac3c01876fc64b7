#pragma once
/// \file cgal_arap.h
/// CGAL 5.5 Surface_mesh_deformation (GPL-3.0-or-later; docs/baselines.md §1(a)) behind the Deformer
/// interface: `arap` (ORIGINAL_ARAP, Sorkine & Alexa 2007), `sr-arap` (SRE_ARAP, Levi & Gotsman 2014)
/// and `spokes-rims` (SPOKES_AND_RIMS, Chao et al. 2010). ROI = S ∪ H ∪ I, control vertices = H ∪ I
/// with targets T_λ(x); O ∪ Fx lie outside the ROI (CGAL fixes the ROI's outer one-ring itself).
/// CGAL's default solver (Eigen SparseLU) only: UmfPackLU crashes (use-after-free, see docs/baselines.md §1(a)).
/// No CGAL type appears here; the CGAL objects live in cgal_arap.cpp.
///
/// Each deform(λ) starts from the rest shape (CGAL reset(): rest positions, identity rotations), so a
/// frame does not depend on the frames before it. After CGAL's solve, H ∪ I are written exactly at
/// T_λ(x); CGAL's own deviation on them is reported by last_constraint_error().

#include <memory>

#include "deform/deformer.h"

namespace vfsd {

enum class ArapVariant { Original, SmoothRotationEnhanced, SpokesAndRims };

/// "arap", "sr-arap", "spokes-rims".
const char* arap_method_name(ArapVariant variant);

struct ArapSettings {
  ArapVariant variant = ArapVariant::Original;  ///< which CGAL algorithm tag. Default ORIGINAL_ARAP.
  int iterations = 10;          ///< local/global iterations per frame (≥ 1). Default 10.
  double tolerance = 1e-4;      ///< stop when the relative energy change is below this (≥ 0; 0 = run all
                                ///< iterations, skipping the energy evaluation). Default 1e-4.
  double sre_alpha = 0.02;      ///< SRE_ARAP bending weight (CGAL's default, scaled by total area; > 0).
  bool compute_normals = true;  ///< recompute vertex normals of the deformed mesh. Default true.
  /// \throw InvalidInput naming the field and value.
  void validate() const;
};

class CgalArapDeformer final : public Deformer {
 public:
  explicit CgalArapDeformer(ArapSettings settings = {});
  ~CgalArapDeformer() override;
  std::string method() const override { return arap_method_name(settings_.variant); }
  /// Builds the CGAL::Surface_mesh, the deformation object (weights), the ROI and control sets and
  /// calls preprocess() (assembly + SparseLU). Timed in setup_ms().
  /// \throw InvalidInput (naming the method) for the bad inputs of split_constraints or a face that
  ///        cannot enter a halfedge mesh; SolverFailure when preprocess() fails.
  void prepare(std::shared_ptr<const Problem> problem) override;
  DeformResult deform(double amount) override;
  /// Largest distance between CGAL's solution and T_λ(x) over H ∪ I in the last deform() (before the
  /// exact targets are written back).
  double last_constraint_error() const { return constraint_error_; }

 private:
  struct Impl;
  ArapSettings settings_;
  std::unique_ptr<Impl> impl_;
  double constraint_error_ = 0.0;
};

}  // namespace vfsd
