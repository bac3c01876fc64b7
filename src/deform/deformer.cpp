#include "deform/deformer.h"

#include <cmath>

#include "core/errors.h"

namespace vfsd {

void Deformer::require_deformable(bool prepared, double amount) const {
  const std::string who = backend() == "cpu" ? method() : method() + " (" + backend() + ")";
  VFSD_CHECK(prepared, who, ": deform() before prepare()");
  VFSD_CHECK(std::isfinite(amount), who, ": amount must be finite, got ", amount);
}

void require_finite_result(const DeformResult& result, const std::string& method) {
  for (int v = 0; v < result.positions.rows(); ++v)
    if (!result.positions.row(v).allFinite())
      VFSD_THROW(SolverFailure, method, ": non-finite position at vertex ", v, "; nothing written");
}

}  // namespace vfsd
