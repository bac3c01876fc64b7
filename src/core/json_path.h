#pragma once
/// \file json_path.h
/// The one key-path syntax of the testbed (docs/design.md "Report (JSON) keys"): dot-separated object
/// keys, e.g. "metrics.surface_distortion.conformal_p95". Used by the metric columns, the experiment
/// CSV and its reports, and `vfsd compare`.

#include <nlohmann/json.hpp>
#include <string>

namespace vfsd {

/// The value at `dotted_key` below `j`, or nullptr when a key is missing or a step is not an object.
/// An empty key names `j` itself.
const nlohmann::json* json_at_path(const nlohmann::json& j, const std::string& dotted_key);

}  // namespace vfsd
