// Issue 9, point 6: a catalogue of bad inputs (tests/data/bad/, see its README.md). Each runs the built
// `vfsd` and asserts the exit code (2 for bad input, 1 where the work fails, 0 where the testbed accepts the
// file and says what it cannot measure) and the message (the file name and the problem).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reliability_support.h"

namespace vfsd::reliability {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

struct BadCase {
  std::string args;                    ///< with {bad} for tests/data/bad/ and {tmp} for the temp folder
  int code;
  std::vector<std::string> messages;   ///< each must appear in the output
};

std::string expand(std::string s) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{bad}", bad_dir()},
                                   std::pair<std::string, std::string>{"{tmp}", temp_dir().string() + "/"}})
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
      s.replace(at, key.size(), value);
  return s;
}

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.args; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitCodeAndMessage) {
  const BadCase& c = GetParam();
  const CliRun r = run_vfsd(expand(c.args));
  EXPECT_EQ(r.code, c.code) << r.out;
  for (const auto& m : c.messages) EXPECT_THAT(r.out, HasSubstr(expand(m)));
  if (c.code != 0) {
    // One line on stderr, no crash report, no stack trace.
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_THAT(r.out, AllOf(Not(HasSubstr("terminate")), Not(HasSubstr("Sanitizer")), Not(HasSubstr("internal error"))));
  }
}

// `vfsd info FILE`: the readers.
INSTANTIATE_TEST_SUITE_P(Readers, BadInput, ::testing::Values(
    BadCase{"info {bad}empty.off", 2, {"{bad}empty.off", "empty file"}},
    BadCase{"info {bad}garbage.off", 2, {"{bad}garbage.off", "malformed OFF"}},
    BadCase{"info {bad}garbage.obj", 2, {"{bad}garbage.obj", "malformed OBJ"}},
    BadCase{"info {bad}garbage.ply", 2, {"{bad}garbage.ply", "malformed PLY", "missing 'ply' magic line"}},
    BadCase{"info {bad}garbage.stl", 2, {"{bad}garbage.stl", "malformed STL"}},
    BadCase{"info {bad}huge_counts.off", 2, {"{bad}huge_counts.off", "announces 2000000000 vertices", "more than"}},
    BadCase{"info {bad}huge_counts.ply", 2, {"{bad}huge_counts.ply", "announces 4000000000 'vertex' elements"}},
    BadCase{"info {bad}huge_counts.stl", 2, {"{bad}huge_counts.stl", "malformed STL"}},
    BadCase{"info {bad}huge_list.ply", 2, {"{bad}huge_list.ply", "truncated in element 'face' 0"}},
    BadCase{"info {bad}truncated.off", 2, {"{bad}truncated.off", "truncated", "file ends after 2 faces"}},
    BadCase{"info {bad}truncated.ply", 2, {"{bad}truncated.ply", "truncated in element 'face'"}},
    BadCase{"info {bad}truncated.stl", 2, {"{bad}truncated.stl", "empty mesh"}},
    BadCase{"info {bad}malformed_coordinate.off", 2, {"{bad}malformed_coordinate.off", "vertex 1: cannot parse coordinate 'zero'"}},
    BadCase{"info {bad}nan_coordinate.off", 2, {"{bad}nan_coordinate.off", "vertex 2", "not a finite number"}},
    BadCase{"info {bad}index_out_of_range.off", 2, {"{bad}index_out_of_range.off", "face 3: vertex index 9 out of range [0, 4)"}},
    BadCase{"info {bad}index_out_of_range.obj", 2, {"{bad}index_out_of_range.obj", "malformed OBJ"}},
    BadCase{"info {bad}repeated_index.off", 2, {"{bad}repeated_index.off", "face 3 repeats a vertex index"}},
    BadCase{"info {bad}no_faces.off", 2, {"{bad}no_faces.off", "empty mesh (3 vertices, 0 faces)"}},
    BadCase{"info {bad}no_faces.obj", 2, {"{bad}no_faces.obj", "malformed OBJ"}},
    BadCase{"info {bad}unknown.xyz", 2, {"{bad}unknown.xyz", "unknown mesh extension '.xyz'"}},
    BadCase{"info {bad}does_not_exist.off", 2, {"{bad}does_not_exist.off", "cannot open"}},
    BadCase{"info {bad}", 2, {"unknown mesh extension"}},
    // Readable meshes with topology problems: described, not refused.
    BadCase{"info {bad}open.off", 0, {"closed                no (3 boundary edges)"}},
    BadCase{"info {bad}nonmanifold.off", 0, {"manifold              no (1 non-manifold edges"}},
    BadCase{"info {bad}inside_out.off", 0, {"negative: inside-out"}},
    BadCase{"info {bad}degenerate_faces.off", 0, {"degenerate faces      2"}}));

// `vfsd metrics REST DEFORMED`: mismatched pairs are refused; undefined volumes are null with the reason.
INSTANTIATE_TEST_SUITE_P(Metrics, BadInput, ::testing::Values(
    BadCase{"metrics {bad}tet.off {bad}mismatched_vertex_count.off --no-field", 2,
            {"{bad}mismatched_vertex_count.off: 5 vertices, but {bad}tet.off has 4"}},
    BadCase{"metrics {bad}tet.off {bad}mismatched_faces.off --no-field", 2,
            {"{bad}mismatched_faces.off: face 0 is (0, 1, 2), but in {bad}tet.off it is (0, 2, 1)"}},
    BadCase{"metrics {bad}garbage.ply {bad}tet.off --no-field", 2, {"{bad}garbage.ply", "malformed PLY"}},
    BadCase{"metrics {bad}tet.off {bad}truncated.off --no-field", 2, {"{bad}truncated.off", "truncated"}},
    BadCase{"metrics {bad}open.off {bad}open.off --no-field", 0, {"the mesh is not closed"}},
    BadCase{"metrics {bad}nonmanifold.off {bad}nonmanifold.off --no-field", 0, {"the mesh is not closed", "non-manifold"}},
    BadCase{"metrics {bad}inside_out.off {bad}inside_out.off --no-field", 0, {"inside-out"}},
    BadCase{"metrics {bad}degenerate_faces.off {bad}degenerate_faces.off --no-field", 0, {"inside-out or flat"}}));

// `vfsd deform SCENARIO`: scenarios and the meshes they name.
INSTANTIATE_TEST_SUITE_P(Deform, BadInput, ::testing::Values(
    BadCase{"deform {bad}scenario_garbage_mesh.json -o {tmp}x.off", 2, {"{bad}garbage.off", "malformed OFF"}},
    BadCase{"deform {bad}scenario_missing_mesh.json -o {tmp}x.off", 2, {"{bad}does_not_exist.off", "cannot open"}},
    BadCase{"deform {bad}scenario_huge_counts_mesh.json -o {tmp}x.off", 2, {"{bad}huge_counts.ply", "4000000000"}},
    BadCase{"deform {bad}scenario_truncated.json -o {tmp}x.off", 2, {"{bad}scenario_truncated.json", "JSON parse error"}},
    BadCase{"deform {bad}scenario_unknown_key.json -o {tmp}x.off", 2, {"{bad}scenario_unknown_key.json", "key 'motoin'", "unknown key"}},
    BadCase{"deform {bad}scenario_nan_threshold.json -o {tmp}x.off", 2, {"{bad}scenario_nan_threshold.json", "JSON parse error"}},
    BadCase{"deform {bad}garbage.off -o {tmp}x.off", 2, {"{bad}garbage.off", "JSON parse error"}},
    BadCase{"deform {bad}does_not_exist.json -o {tmp}x.off", 2, {"{bad}does_not_exist.json", "cannot open"}},
    BadCase{"deform {bad}cylinder_ok.json -o {tmp}x.xyz", 2, {"{tmp}x.xyz", "unknown mesh extension"}},
    BadCase{"deform {bad}cylinder_ok.json --amount nan -o {tmp}x.off", 2, {"--amount"}}));

TEST(BadInputDeform, BrokenTopologyIsDeformedAndTheVolumeIsNullWithTheReason) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cylinder_ok", ""},
      {"cylinder_open", "the mesh is not closed"},
      {"cylinder_inside_out", "inside-out"},
      {"cylinder_nonmanifold", "the mesh is not closed"}};
  for (const auto& [name, reason] : cases) {
    SCOPED_TRACE(name);
    const fs::path out = temp_dir() / (name + ".off"), report = temp_dir() / (name + ".json");
    const CliRun r = run_vfsd("deform " + bad_dir() + name + ".json -q --method vfsd -o " + out.string() + " -r " +
                              report.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(off_file_is_finite(out));
    const auto j = nlohmann::json::parse(read_file(report));
    EXPECT_TRUE(all_numbers_finite(j));
    EXPECT_EQ(j["integration"]["band_violations"], 0);
    if (reason.empty()) {
      EXPECT_LT(std::abs(j["metrics"]["volume_change_pct"].get<double>()), 1.0);
    } else {
      EXPECT_TRUE(j["metrics"]["volume_change_pct"].is_null());
      EXPECT_THAT(j["metrics"]["volume_null_reason"].get<std::string>(), HasSubstr(reason));
    }
  }
}

TEST(BadInputDeform, FailuresWriteNothing) {
  const fs::path out = temp_dir() / "never.off", report = temp_dir() / "never.json";
  for (const char* scenario : {"scenario_garbage_mesh.json", "scenario_truncated.json", "scenario_unknown_key.json"}) {
    const CliRun r = run_vfsd(std::string("deform ") + bad_dir() + scenario + " -o " + out.string() + " -r " + report.string());
    EXPECT_EQ(r.code, 2) << scenario;
    EXPECT_FALSE(fs::exists(out)) << scenario;
    EXPECT_FALSE(fs::exists(report)) << scenario;
  }
}

}  // namespace
}  // namespace vfsd::reliability
