#pragma once
// Small on-the-fly fixtures for the datasets_gen tests.
#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

namespace vfsd::test {

class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<unsigned> counter{0};
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("vfsd_datasets_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::ofstream(p) << content;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// A generator spec bending a builtin capsule (finger) along z: inner loop near the tip, outer near the
/// base. `extra` is spliced into the top-level object (e.g. ,"refine":false).
inline std::string finger_spec(const std::string& name, const std::string& mesh, double z_inner = 3.0,
                               double z_outer = 1.0, const std::string& inner_extra = "", const std::string& extra = "") {
  return R"({"name":")" + name + R"(","mesh":")" + mesh + R"(",
    "inner":{"plane":{"point":[0,0,)" + std::to_string(z_inner) + R"(],"normal":[0,0,1]},"points":12)" + inner_extra + R"(},
    "outer":{"plane":{"point":[0,0,)" + std::to_string(z_outer) + R"(],"normal":[0,0,-1]},"points":12},
    "joint":{"between":0.5},
    "motion":{"type":"rotate","axis":[1,0,0],"angle_deg":60})" + extra + "}";
}

}  // namespace vfsd::test
