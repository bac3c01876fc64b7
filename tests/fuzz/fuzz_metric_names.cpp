// The metric names of the registry (src/metrics/metric_registry.cpp) for the standalone fuzz build of the
// experiment parser, which links no metric. vfsd_sweep_test (ExperimentSpec.FuzzMetricNamesAreTheRegistrys)
// checks that this list is the registry's.
#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

const std::vector<std::string>& known_metric_names() {
  static const std::vector<std::string> names = {"volume",    "self_intersections", "distortion",
                                                 "field_distortion", "regions", "reference_error",
                                                 "hausdorff", "static_contact", "attribution"};
  return names;
}

}  // namespace vfsd::sweep
