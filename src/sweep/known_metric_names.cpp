// The parser's view of the metric registry (experiment_spec.h): kept out of experiment_spec.cpp so the
// parser links without the metrics (tests/fuzz builds it alone).
#include "metrics/metric_registry.h"
#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

const std::vector<std::string>& known_metric_names() {
  static const std::vector<std::string> names = metric_names();
  return names;
}

}  // namespace vfsd::sweep
