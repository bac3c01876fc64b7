// The parser's view of the metric and method registries (experiment_spec.h): kept out of
// experiment_spec.cpp so the parser links without them (tests/fuzz builds it alone).
#include "methods/method_registry.h"
#include "metrics/metric_registry.h"
#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

const std::vector<std::string>& known_metric_names() {
  static const std::vector<std::string> names = metric_names();
  return names;
}

std::string canonical_method_name(const std::string& name_or_alias) {
  const MethodInfo* info = find_method(name_or_alias);
  return info != nullptr ? info->name : name_or_alias;
}

}  // namespace vfsd::sweep
