#pragma once
/// \file deformer.h
/// The interface every method implements (VFSD on CPU and GLSL, the Laplacian family, LSE, ARAP):
/// prepare once per problem (boundaries and regions), deform per amount λ of the motion.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "deform/jacobian_normals.h"
#include "deform/problem.h"
#include "deform/refine_settings.h"
#include "mesh/mesh.h"

namespace vfsd {

/// Path-line statistics of a VFSD deformation (absent for other methods).
struct IntegrationStats {
  double steps_mean = 0.0;     ///< accepted steps per support vertex
  int steps_max = 0;           ///< most accepted steps of one support vertex
  long long rejected = 0;      ///< rejected steps over all support vertices
  long long evaluations = 0;   ///< field evaluations over all support vertices
  int band_violations = 0;     ///< support vertices inside a tube at t = 1 (must be 0)
};

struct DeformResult {
  Positions positions;                          ///< #V×3 deformed positions, rest vertex order
  Positions normals;                            ///< #V×3 unit vertex normals of the deformed mesh
  std::optional<IntegrationStats> integration;  ///< VFSD only
  double deform_ms = 0.0;                       ///< the method's per-frame work (integration / solve)
  double normals_ms = 0.0;                      ///< normal recomputation
};

class Deformer {
 public:
  virtual ~Deformer() = default;
  /// The method name of docs/design.md ("vfsd", "membrane", ...).
  virtual std::string method() const = 0;
  /// "cpu" or "glsl".
  virtual std::string backend() const { return "cpu"; }
  /// Once per problem: whatever can be reused across amounts (factorisations, field set-up).
  /// \throw InvalidInput when the problem does not suit the method; SolverFailure on numerical failure.
  virtual void prepare(std::shared_ptr<const Problem> problem) = 0;
  /// Deforms the rest mesh by amount λ of the motion (λ = 1: the full motion).
  /// \pre prepare() succeeded.
  virtual DeformResult deform(double amount) = 0;
  /// Backend facts for the report's "backend_info" (e.g. GL_RENDERER, GL_VERSION); empty for CPU methods.
  virtual std::vector<std::pair<std::string, std::string>> backend_info() const { return {}; }
  /// A finer split of the last deform()'s time in milliseconds (e.g. upload, dispatch, readback,
  /// normals), merged into the report's "timing_ms"; empty for CPU methods.
  virtual std::vector<std::pair<std::string, double>> timing_split_ms() const { return {}; }
  /// The problem whose rest mesh the results of deform() index, when it is not the prepared one (a
  /// refining method's refined problem, deform/refined_vfsd_deformer.h): reports, metrics and written
  /// meshes then use it. nullptr (default): the prepared problem.
  virtual std::shared_ptr<const Problem> result_problem() const { return nullptr; }
  /// The refinement report of a refining method (the report's "refinement" block); nullptr otherwise.
  virtual const RefineReport* refinement() const { return nullptr; }
  /// The Jacobian normals (deform/jacobian_normals.h) of the prepared problem's vertices at amount λ computed
  /// by this backend itself (the GLSL deformer integrates F in its compute shader); nullopt (default) where the
  /// backend has none of its own: callers then use the CPU's jacobian_normals(). \pre prepare() succeeded.
  virtual std::optional<JacobianNormals> backend_jacobian_normals(double amount) {
    (void)amount;
    return std::nullopt;
  }
  /// Wall time of the last prepare(), in milliseconds.
  double setup_ms() const { return setup_ms_; }

 protected:
  /// The preconditions every deform() shares: prepare() succeeded and the amount is finite.
  /// \throw InvalidInput naming the method (and backend) otherwise.
  void require_deformable(bool prepared, double amount) const;

  double setup_ms_ = 0.0;
};

/// Throws SolverFailure naming `method` if any position is NaN or infinite (the final check before
/// anything is written).
void require_finite_result(const DeformResult& result, const std::string& method);

}  // namespace vfsd
