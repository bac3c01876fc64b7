#include "baselines/baseline_factory.h"

#include "baselines/cgal_arap.h"
#include "baselines/lse_deformer.h"
#include "baselines/polyharmonic_deformer.h"

namespace vfsd {

std::vector<std::string> baseline_method_names() {
  return {"membrane", "thin-plate", "minimal-variation", "lse", "arap", "sr-arap", "spokes-rims"};
}

std::unique_ptr<Deformer> make_baseline_deformer(const std::string& name, int threads) {
  (void)threads;
  for (int k = 1; k <= 3; ++k)
    if (name == polyharmonic_method_name(k)) return std::make_unique<PolyharmonicDeformer>(PolyharmonicSettings{.order = k});
  if (name == "lse") return std::make_unique<LseDeformer>();
  for (ArapVariant v : {ArapVariant::Original, ArapVariant::SmoothRotationEnhanced, ArapVariant::SpokesAndRims})
    if (name == arap_method_name(v)) return std::make_unique<CgalArapDeformer>(ArapSettings{.variant = v});
  return nullptr;
}

}  // namespace vfsd
