// libFuzzer target: every input is written to a temporary file once per extension (.off .obj .ply .stl)
// and read back through vfsd::read_mesh, the project's IO layer over CGAL's readers (fuzz_contracts.h).
#include <unistd.h>

#include <filesystem>
#include <string>

#include "fuzz_contracts.h"

namespace {
const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
    auto d = base / ("vfsd_fuzz_mesh_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vfsd::fuzz::mesh_reader_contract(data, size, work_dir());
  return 0;
}
