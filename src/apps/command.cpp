#include "apps/command.h"

#include <cctype>
#include <filesystem>
#include <iostream>

#include "core/errors.h"
#include "mesh/builtin.h"
#include "metrics/vdb_export.h"

namespace vfsd::app {

int run_guarded(const std::string& command, const std::function<int()>& body) {
  const std::string who = "vfsd " + command + ": ";
  try {
    return body();
  } catch (const InvalidInput& e) {
    std::cerr << who << e.what() << "\n";
    return kBadInput;
  } catch (const IoError& e) {
    std::cerr << who << e.what() << "\n";
    return kBadInput;
  } catch (const CLI::Error& e) {
    std::cerr << who << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << who << e.what() << "\n";
    return kWorkFailed;
  }
}

void require_ply_extension(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  VFSD_CHECK(ext == ".ply", option, " '", path, "': must end in .ply");
}

void require_vdb_export(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  VFSD_CHECK(ext == ".vdb", option, " '", path, "': must end in .vdb");
  VFSD_CHECK(vdb_export_supported(), option, " '", path, "': this build has no OpenVDB (no .vdb output)");
}

void require_distinct_paths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  namespace fs = std::filesystem;
  const auto key = [](const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    return ec ? fs::absolute(path).lexically_normal().string() : p.string();
  };
  std::vector<std::pair<NamedPath, std::string>> seen;  // (option and path, key) of the inputs and outputs so far
  for (const auto& in : inputs)
    if (!in.second.empty() && !is_builtin_spec(in.second)) seen.push_back({in, key(in.second)});
  for (const auto& out : outputs) {
    if (out.second.empty()) continue;
    const std::string k = key(out.second);
    for (const auto& [other, other_key] : seen)
      VFSD_CHECK(other_key != k, out.first, " '", out.second, "': the same file as ", other.first, " '", other.second,
                 "' (it would be overwritten)");
    seen.push_back({out, k});
  }
}

CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v)) return "expected a number, got '" + text + "'";
        return v >= 0 ? std::string() : "must be >= 0, got " + text;
      },
      "NONNEGATIVE");
}

void print_ply_quantities_line(std::ostream& os, const std::string& path, const std::vector<std::string>& left_out) {
  os << "  ply quantities  " << path;
  if (!left_out.empty()) {
    os << " (left out:";
    for (const auto& n : left_out) os << ' ' << n << (&n == &left_out.back() ? "" : ",");
    os << ')';
  }
  os << '\n';
}

}  // namespace vfsd::app
