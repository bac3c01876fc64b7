// `vfsd render` through the built binary: a scenario renders to a PNG of the requested size (read
// from the PNG header), and bad input exits 2 with one line naming the bad value and writes nothing.
// Rendering needs a GL context (OSMesa or EGL); where none exists the rendering tests skip (the
// bad-input test runs on the null engine, so it runs everywhere).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path out_dir() { return cli::temp_dir("vfsd_render_cli_test"); }

std::string box_scenario() { return cli::scenario_dir() + "box_bend90.json"; }

/// Width and height from a PNG's signature and IHDR chunk; {-1, -1} when the file is not a PNG.
std::pair<long, long> png_size(const fs::path& path) {
  std::array<unsigned char, 24> h{};
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(h.data()), h.size())) return {-1, -1};
  constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(kSignature.begin(), kSignature.end(), h.begin()) || std::string(&h[12], &h[16]) != "IHDR")
    return {-1, -1};
  auto be32 = [&](int at) {
    return (long{h[at]} << 24) | (long{h[at + 1]} << 16) | (long{h[at + 2]} << 8) | long{h[at + 3]};
  };
  return {be32(16), be32(20)};
}

/// True when `r` failed for want of a GL context (exit 1, the message naming the backend).
bool no_gl(const cli::CliRun& r) { return r.code == 1 && r.out.find("GL") != std::string::npos; }

TEST(RenderCli, ScenarioRendersPngOfRequestedSize) {
  const fs::path png = out_dir() / "box.png";
  fs::remove(png);
  const cli::CliRun r = cli::vfsd("render " + box_scenario() + " -W 123 -H 77 --title BOX -o " + png.string());
  if (no_gl(r)) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("123x77"));
  ASSERT_TRUE(fs::exists(png));
  EXPECT_EQ(png_size(png), (std::pair<long, long>{123, 77}));
}

TEST(RenderCli, HeatMapOfDeformedMeshRenders) {
  const fs::path mesh = out_dir() / "bent.off", png = out_dir() / "bent.png";
  const cli::CliRun d = cli::vfsd("deform " + box_scenario() + " -q -o " + mesh.string());
  ASSERT_EQ(d.code, 0) << d.out;
  const cli::CliRun r = cli::vfsd("render " + box_scenario() + " -d " + mesh.string() +
                                  " -c distortion --fit moving -q -W 64 -H 48 -o " + png.string());
  if (no_gl(r)) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;  // -q
  EXPECT_EQ(png_size(png), (std::pair<long, long>{64, 48}));
}

TEST(RenderCli, RefinedMeshRendersOverItsRestMesh) {
  // vfsd compare writes a connectivity-changing method's rest mesh beside its deformed one; render takes
  // it as the scenario's rest mesh, so the refined result is drawn with its regions like every method.
  const fs::path dir = out_dir() / "refined_compare", png = out_dir() / "refined.png";
  fs::remove_all(dir);
  const cli::CliRun c = cli::vfsd("compare " + box_scenario() + " --methods vfsd-refined --amounts 1 -o " + dir.string());
  ASSERT_EQ(c.code, 0) << c.out;
  const fs::path rest = dir / "vfsd-refined_rest.off", bent = dir / "vfsd-refined_1.off";
  ASSERT_TRUE(fs::exists(rest));
  ASSERT_TRUE(fs::exists(bent));
  const auto vertices = [](const fs::path& off) {  // the OFF header's vertex count
    std::ifstream in(off);
    std::string magic;
    long v = -1;
    in >> magic >> v;
    return v;
  };
  EXPECT_EQ(vertices(rest), vertices(bent));
  const cli::CliRun plain = cli::vfsd("render " + box_scenario() + " -d " + bent.string() + " --engine null -q -o " +
                                      png.string());
  EXPECT_EQ(plain.code, 2) << plain.out;  // more vertices than the scenario's rest mesh
  const cli::CliRun r = cli::vfsd("render " + box_scenario() + " --rest-mesh " + rest.string() + " -d " + bent.string() +
                                  " -c labels -q -W 64 -H 48 -o " + png.string());
  if (no_gl(r)) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(png_size(png), (std::pair<long, long>{64, 48}));
}

TEST(RenderCli, BadInputExitsTwoWithOneLineNamingItAndWritesNothing) {
  struct Case {
    std::string args, named;
  };
  const std::string s = box_scenario();
  for (const Case& c : {Case{s + " --color bogus", "bogus"}, Case{s + " --fit sideways", "sideways"},
                        Case{s + " --colormap jet", "jet"}, Case{s + " --width 9", "9x600"},
                        Case{s + " --range 3,1", "--range"}, Case{s + " --view 1,0", "--view"},
                        Case{s + " -d 'builtin:box'", "builtin:box"}, Case{"'builtin:box' -c labels", "labels"},
                        Case{s + " -c area", "--deformed"}, Case{s + " --engine vulkan", "vulkan"},
                        Case{s + " --eye 1,2,3", "--target"}, Case{"'builtin:box' --rest-mesh r.off", "--rest-mesh"},
                        Case{"/nonexistent/scene.json", "/nonexistent/scene.json"}}) {
    const fs::path png = out_dir() / "bad.png";
    fs::remove(png);
    // The null engine where the case names none: the input is checked before anything renders.
    const std::string engine = c.args.find("--engine") == std::string::npos ? " --engine null" : "";
    const cli::CliRun r = cli::vfsd("render " + c.args + engine + " -o " + png.string());
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.named)) << c.args;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << ": " << r.out;
    EXPECT_FALSE(fs::exists(png)) << c.args;
  }
  const fs::path jpg = out_dir() / "bad.jpg";
  const cli::CliRun r = cli::vfsd("render " + s + " -o " + jpg.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("bad.jpg"));
  EXPECT_FALSE(fs::exists(jpg));
}

}  // namespace
