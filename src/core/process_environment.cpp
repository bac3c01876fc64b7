#include "core/process_environment.h"

#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#if defined(__linux__) && defined(__GLIBC__)
#include <unistd.h>
#endif

namespace vfsd {

void start_with_process_environment(char** argv) {
#if defined(__linux__) && defined(__GLIBC__)
  // (variable, value before) of every change, to restore when the exec fails.
  std::vector<std::pair<const char*, std::optional<std::string>>> changed;
  const auto set = [&changed](const char* name, const std::string& value) {
    const char* before = std::getenv(name);
    std::optional<std::string> old = before != nullptr ? std::optional<std::string>(before) : std::nullopt;
    if (setenv(name, value.c_str(), 1) == 0) changed.emplace_back(name, std::move(old));
  };
#if !defined(__SANITIZE_ADDRESS__)
  const char* opt = std::getenv("VFSD_HUGE_PAGES");
  if (opt == nullptr || std::string(opt) != "0") {
    const char* current = std::getenv("GLIBC_TUNABLES");
    const std::string tunables = current != nullptr ? current : "";
    // Also stops a second exec: the re-executed program finds the tunable set.
    if (tunables.find("glibc.malloc.hugetlb") == std::string::npos)
      set("GLIBC_TUNABLES", tunables + (tunables.empty() ? "" : ":") + "glibc.malloc.hugetlb=1");
  }
#endif
  if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr) set("OPENBLAS_NUM_THREADS", "1");
  if (changed.empty()) return;
  execv("/proc/self/exe", argv);
  // exec failed: run on with the environment as it was
  for (const auto& [name, old] : changed) {
    if (old) {
      setenv(name, old->c_str(), 1);
    } else {
      unsetenv(name);
    }
  }
#else
  (void)argv;
#endif
}

bool huge_page_malloc_requested() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables == nullptr) return false;
  const std::string t = tunables;
  const std::string key = "glibc.malloc.hugetlb=";
  const auto at = t.find(key);
  return at != std::string::npos && at + key.size() < t.size() && t[at + key.size()] != '0';
}

}  // namespace vfsd
