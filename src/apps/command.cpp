#include "apps/command.h"

#include <cctype>
#include <filesystem>
#include <iostream>

#include "core/errors.h"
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
