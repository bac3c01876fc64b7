// The metric names of the registry (src/metrics/metric_registry.cpp) for the standalone fuzz build of the
// experiment parser, which links no metric (and no method: aliases are not resolved here, so the fuzzer
// does not exercise the alias half of the duplicate-method check). vfsd_sweep_test (ExperimentSpec.FuzzMetricNamesAreTheRegistrys)
// checks that this list is the registry's.
#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

const std::vector<std::string>& known_metric_names() {
  static const std::vector<std::string> names = {"volume",    "self_intersections", "distortion",
                                                 "field_distortion", "regions", "reference_error",
                                                 "hausdorff", "static_contact", "attribution"};
  return names;
}

std::string canonical_method_name(const std::string& name_or_alias) { return name_or_alias; }

}  // namespace vfsd::sweep
