#pragma once
/// \file baseline_factory.h
/// Names and construction of the boundary-constraint baselines (DESIGN.md method names).

#include <memory>
#include <string>
#include <vector>

#include "deform/deformer.h"

namespace vfsd {

/// {"membrane", "thin-plate", "minimal-variation", "lse", "arap", "sr-arap", "spokes-rims"}.
std::vector<std::string> baseline_method_names();

/// The deformer for a baseline name with its default settings, or nullptr for an unknown name.
/// `threads` is accepted for interface symmetry; the baselines run single-threaded (Eigen sparse
/// Cholesky and CGAL's SparseLU are sequential).
std::unique_ptr<Deformer> make_baseline_deformer(const std::string& name, int threads);

}  // namespace vfsd
