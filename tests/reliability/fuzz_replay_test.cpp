// Replays the fuzz seed corpora (tests/fuzz/corpus/<target>/) and every earlier fuzz finding
// (tests/fuzz/regressions/<target>/) through the same contracts the libFuzzer targets check
// (tests/fuzz/fuzz_contracts.h), in the normal GCC build: a finding stays fixed without clang.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "fuzz_contracts.h"
#include "reliability_support.h"

namespace vfsd::reliability {
namespace {

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(VFSD_SOURCE_DIR) / "tests/fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class Contract>
void replay(const std::string& target, Contract&& contract) {
  const auto files = inputs(target);
  EXPECT_FALSE(files.empty()) << "no seed corpus for " << target;
  for (const auto& f : files) {
    const std::string data = bytes(f);
    const auto* p = reinterpret_cast<const std::uint8_t*>(data.data());
    try {
      contract(p, data.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
}

TEST(FuzzReplay, MeshReader) {
  const fs::path dir = temp_dir() / "fuzz_mesh";
  fs::create_directories(dir);
  replay("mesh_reader", [&](const std::uint8_t* p, std::size_t n) { fuzz::mesh_reader_contract(p, n, dir); });
}

TEST(FuzzReplay, Scenario) { replay("scenario", fuzz::scenario_contract); }

#ifdef VFSD_FUZZ_HAVE_EXPERIMENTS
TEST(FuzzReplay, Experiment) { replay("experiment", fuzz::experiment_contract); }
#endif

TEST(FuzzReplay, BadInputsHonourTheReaderContract) {
  // The catalogue of tests/data/bad/ through the same contract, under every extension.
  const fs::path dir = temp_dir() / "fuzz_bad";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(bad_dir())) {
    const std::string data = bytes(e.path());
    try {
      fuzz::mesh_reader_contract(reinterpret_cast<const std::uint8_t*>(data.data()), data.size(), dir);
    } catch (const std::exception& ex) {
      ADD_FAILURE() << e.path() << ": " << ex.what();
    }
  }
}

}  // namespace
}  // namespace vfsd::reliability
