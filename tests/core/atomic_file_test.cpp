#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/errors.h"

namespace vfsd {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("vfsd_core_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, WritesCompleteContent) {
  const auto d = fresh_dir("write");
  write_text_atomically(d / "a.txt", "hello\n");
  EXPECT_EQ(slurp(d / "a.txt"), "hello\n");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
}

TEST(AtomicFile, FailedWriterKeepsOldContentAndLeavesNoTemporary) {
  const auto d = fresh_dir("fail");
  write_text_atomically(d / "a.txt", "old");
  EXPECT_THROW(write_file_atomically(d / "a.txt",
                                     [](std::ostream& os) {
                                       os << "partial";
                                       throw SolverFailure("interrupted");
                                     }),
               SolverFailure);
  EXPECT_EQ(slurp(d / "a.txt"), "old");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, MissingFolderIsAnIoErrorNamingThePath) {
  try {
    write_text_atomically("/nonexistent_vfsd_dir/x.txt", "x");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_vfsd_dir/x.txt"), std::string::npos);
  }
}

TEST(AtomicFile, TemporaryKeepsTheExtension) {
  EXPECT_EQ(temporary_path_for("/tmp/out.ply").extension(), ".ply");
}

}  // namespace
}  // namespace vfsd
