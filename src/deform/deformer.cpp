#include "deform/deformer.h"

#include "core/errors.h"

namespace vfsd {

void require_finite_result(const DeformResult& result, const std::string& method) {
  for (int v = 0; v < result.positions.rows(); ++v)
    if (!result.positions.row(v).allFinite())
      VFSD_THROW(SolverFailure, method, ": non-finite position at vertex ", v, "; nothing written");
}

}  // namespace vfsd
