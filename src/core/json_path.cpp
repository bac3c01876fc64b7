#include "core/json_path.h"

namespace vfsd {

const nlohmann::json* json_at_path(const nlohmann::json& j, const std::string& dotted_key) {
  const nlohmann::json* cur = &j;
  if (dotted_key.empty()) return cur;
  std::size_t start = 0;
  while (true) {
    const auto dot = dotted_key.find('.', start);
    const std::string key = dotted_key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!cur->is_object()) return nullptr;
    const auto it = cur->find(key);
    if (it == cur->end()) return nullptr;
    cur = &*it;
    if (dot == std::string::npos) return cur;
    start = dot + 1;
  }
}

}  // namespace vfsd
