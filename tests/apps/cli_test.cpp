// The `vfsd` tool end to end: exit codes 0/1/2, one-line messages naming the fault, outputs written
// only on success.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "scenario/paper_cylinder.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using cli::CliRun;
using cli::scenario_dir;

/// `vfsd ARGS` (a function named vfsd would clash with the namespace of the scenario builder).
CliRun run_vfsd(const std::string& args) { return cli::vfsd(args); }

fs::path temp_dir() { return cli::temp_dir("vfsd_cli_test"); }

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p;
}

/// The shared paper-style cylinder (scenario/paper_cylinder.h) with rings at zi, zo and a rotation.
std::string cylinder(double zi, double zo, const std::string& rotation = R"("axis":[1,0,0],"angle_deg":90)") {
  ::vfsd::PaperCylinder c;
  c.z_inner = zi;
  c.z_outer = zo;
  c.motion = R"({"type":"rotate",)" + rotation + "}";
  return ::vfsd::paper_cylinder_json(c);
}

TEST(Cli, HelpExitsZero) {
  EXPECT_EQ(run_vfsd("--help").code, 0);
  EXPECT_EQ(run_vfsd("deform --help").code, 0);
  EXPECT_EQ(run_vfsd("regions --help").code, 0);
  EXPECT_EQ(run_vfsd("info --help").code, 0);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_vfsd("").code, 2);
  EXPECT_EQ(run_vfsd("frobnicate").code, 2);
  const CliRun r = run_vfsd("deform");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("scenario"));
}

TEST(Cli, DeformWritesMeshAndReport) {
  const fs::path mesh = temp_dir() / "out.off", report = temp_dir() / "out.json";
  const CliRun r = run_vfsd("deform " + scenario_dir() + "box_bend90.json -o " + mesh.string() + " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("dV/V"));
  EXPECT_TRUE(fs::exists(mesh));
  std::ifstream in(report);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* key : {"\"scenario\"", "\"method\"", "\"backend\"", "\"amount\"", "\"regions\"", "\"timing_ms\"",
                          "\"integration\"", "\"band_violations\"", "\"metrics\"", "\"volume_change_pct\""})
    EXPECT_THAT(ss.str(), HasSubstr(key));
}

// The finger bent toward its static neighbour (experiments/scenarios/finger_thumb_contact.json, a
// builtin two-finger comb; docs/method.md §6.14): refused by default, stopped before the contact with
// --stop-at-contact.
TEST(Cli, DeformRefusesAMotionThroughTheStaticPart) {
  const fs::path mesh = temp_dir() / "finger_refused.off";
  fs::remove(mesh);
  const CliRun r = run_vfsd("deform " + scenario_dir() + "finger_thumb_contact.json -q -o " + mesh.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("finger_thumb_contact.json: contact with the static part at amount"));
  EXPECT_THAT(r.out, HasSubstr("static face"));
  EXPECT_THAT(r.out, HasSubstr("--stop-at-contact deforms to amount"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(mesh));
}

TEST(Cli, CentralBoundaryRunsPastThePreflightRefusal) {
  // Fig. 8's box (paper_figures/scenes/fig8_box_central.json) bent 85°: refused with two boundaries, run
  // with a central boundary placed halfway (docs/method.md §4j).
  std::string sq[3];
  const double zs[3] = {2.5, 1.5, 2.0};
  for (int k = 0; k < 3; ++k) {
    const std::string z = std::to_string(zs[k]);
    sq[k] = "[[0,0," + z + "],[0.5,0," + z + "],[1,0," + z + "],[1,0.5," + z + "],[1,1," + z + "],[0.5,1," + z + "],[0,1," + z +
            "],[0,0.5," + z + "]]";
  }
  const auto scenario = [&](const std::string& central) {
    return R"({"mesh":"builtin:box?size_x=1&size_y=1&size_z=4&nx=16&ny=16&nz=64","boundaries":{"inner":{"points":)" + sq[0] +
           R"(,"threshold":0.05},"outer":{"points":)" + sq[1] + R"(,"threshold":0.05})" + central +
           R"(},"handle":{"knob":[0.5,0.5,4],"joint":[0.5,0.5,2]},"motion":{"type":"rotate","axis":[1,0,0],"angle_deg":85}})";
  };
  const fs::path plain = write("fig8_85.json", scenario(""));
  CliRun r = run_vfsd("deform " + plain.string() + " -q --no-contact-check");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("pre-flight (amount 1)"));
  EXPECT_THAT(r.out, HasSubstr("--central auto"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const fs::path report = temp_dir() / "fig8_85_central.json";
  r = run_vfsd("deform " + plain.string() + " -q --no-contact-check --central auto --metrics volume --report " +
               report.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(std::ifstream(report));
  EXPECT_EQ(j["backend_info"]["central_boundary"], "auto");
  EXPECT_EQ(j["backend_info"]["central_fraction"], "0.5 (chosen)");
  EXPECT_LT(std::abs(j["metrics"]["volume_change_pct"].get<double>()), 0.5);
  // The scenario's own central boundary, given or "auto"; --central none drops it again.
  const fs::path given = write("fig8_85_given.json", scenario(R"(,"central":{"points":)" + sq[2] + R"(,"threshold":0.05})"));
  EXPECT_EQ(run_vfsd("deform " + given.string() + " -q --no-contact-check").code, 0);
  EXPECT_EQ(run_vfsd("deform " + given.string() + " -q --no-contact-check --central none").code, 2);
  const fs::path automatic = write("fig8_85_auto.json", scenario(R"(,"central":"auto")"));
  EXPECT_EQ(run_vfsd("deform " + automatic.string() + " -q --no-contact-check").code, 0);
  // The GLSL backend refuses it with one line (or has no GL context: also exit 2 or 1, never a crash).
  r = run_vfsd("deform " + given.string() + " -q --no-contact-check --method vfsd-glsl");
  EXPECT_NE(r.code, 0) << r.out;
}

TEST(Cli, StopAtContactDeformsJustBeforeTheFirstContact) {
  const fs::path report = temp_dir() / "finger_stopped.json";
  const CliRun r = run_vfsd("deform " + scenario_dir() + "finger_thumb_contact.json -q --stop-at-contact "
                            "--metrics self_intersections,distortion,static_contact --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& c = j["contact"];
  ASSERT_TRUE(c.is_object());
  EXPECT_TRUE(c["contact"].get<bool>());
  EXPECT_TRUE(c["stopped_at_contact"].get<bool>());
  EXPECT_DOUBLE_EQ(c["requested_amount"].get<double>(), 1.0);
  const double amount = j["amount"].get<double>(), star = c["lambda_star"].get<double>();
  EXPECT_GT(amount, 0.0);
  EXPECT_LT(amount, star);
  EXPECT_NEAR(amount, c["lambda_safe"].get<double>() - 0.01, 1e-12);
  EXPECT_EQ(c["regions"][1], "fixed");
  // Before the contact: no new intersecting pair at all, and the metric finds no contact up to there.
  const auto& m = j["metrics"];
  EXPECT_EQ(m["self_intersections_new"].get<long long>(), 0);
  EXPECT_EQ(m["contact_pairs_at_amount"].get<long long>(), 0);
  EXPECT_TRUE(m["contact_lambda"].is_null());
  // Without the check the full motion goes through the neighbour: new pairs, all moving–static.
  const fs::path through = temp_dir() / "finger_through.json";
  const CliRun t = run_vfsd("deform " + scenario_dir() + "finger_thumb_contact.json -q --no-contact-check "
                            "--metrics self_intersections,distortion,static_contact,attribution --report " +
                            through.string());
  ASSERT_EQ(t.code, 0) << t.out;
  std::ifstream tin(through);
  const nlohmann::json tj = nlohmann::json::parse(tin);
  EXPECT_TRUE(tj["contact"].is_null());
  EXPECT_GT(tj["metrics"]["contact_pairs_at_amount"].get<long long>(), 0);
  EXPECT_NEAR(tj["metrics"]["contact_lambda"].get<double>(), star, 1e-12);
  EXPECT_GT(tj["metrics"]["attribution_pairs"]["collision"].get<long long>(), 0);
}

TEST(Cli, PlyQuantitiesOfDeformMetricsAndRegions) {
  // The properties themselves are read back by CGAL's reader in tests/metrics/mesh_quantities_test.cpp;
  // here each command writes its set and says what it left out.
  const std::string scenario = scenario_dir() + "box_bend90.json";
  const fs::path deformed = temp_dir() / "q_deformed.off", q = temp_dir() / "q.ply", qm = temp_dir() / "qm.ply",
                 qr = temp_dir() / "qr.ply";
  auto header = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::string text, line;
    while (std::getline(in, line) && line != "end_header") text += line + "\n";
    return text;
  };
  CliRun r = run_vfsd("deform " + scenario + " -o " + deformed.string() + " --ply-quantities " + q.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("ply quantities  " + q.string() + "\n"));  // vfsd: nothing left out
  for (const char* p : {"property int region\n", "property float displacement\n", "property float det_f_error\n",
                        "property float area_distortion\n", "property float conformal_distortion\n",
                        "property uchar new_self_intersection\n", "property uchar flipped\n"})
    EXPECT_THAT(header(q), HasSubstr(p));
  r = run_vfsd("metrics 'builtin:box?nx=8&ny=8&nz=32' 'builtin:box?nx=8&ny=8&nz=32' --no-field --ply-quantities " + qm.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("left out: region (no scenario), det_f_error ("));
  EXPECT_THAT(header(qm), HasSubstr("property float displacement\n"));
  r = run_vfsd("regions " + scenario + " -o " + (temp_dir() / "labels.csv").string() + " --ply-quantities " + qr.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(header(qr), HasSubstr("element vertex 4610\nproperty double x\nproperty double y\nproperty double z\n"
                                    "property int region\nelement face"));
  r = run_vfsd("deform " + scenario + " --ply-quantities " + (temp_dir() / "q.off").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("--ply-quantities '"));
  EXPECT_THAT(r.out, HasSubstr("must end in .ply"));
}

TEST(Cli, ExportVdbOfDeformAndMetrics) {
  // The grids themselves are read back with OpenVDB in tests/metrics/vdb_export_test.cpp; here the
  // commands write the file, say what it holds and refuse bad options before any work.
  const std::string scenario = write("vdb_cyl.json", cylinder(3.4, 0.6));
  const fs::path v = temp_dir() / "v.vdb", report = temp_dir() / "v_report.json", m = temp_dir() / "m.vdb",
                 deformed = temp_dir() / "v_deformed.off";
  CliRun r = run_vfsd("deform " + scenario + " -o " + deformed.string() + " --export-vdb " + v.string() +
                      " --report " + report.string());
  if (r.code == 2 && r.out.find("no OpenVDB") != std::string::npos) GTEST_SKIP() << "built without OpenVDB";
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("vdb: " + v.string() + ": surface, velocity_t0, velocity_t1 (h = "));
  ASSERT_TRUE(fs::exists(v));
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(report));
  EXPECT_EQ(j["vdb_export"]["grids"], nlohmann::json::parse(R"(["surface","velocity_t0","velocity_t1"])"));
  EXPECT_TRUE(j["vdb_export"]["velocity_unavailable"].is_null());
  EXPECT_GT(j["vdb_export"]["velocity_voxels"].get<long long>(), 1000);
  EXPECT_GT(j["vdb_export"]["level_set_voxels"].get<long long>(), 1000);

  r = run_vfsd("deform " + scenario + " --method membrane --export-vdb " + v.string() + " --vdb-voxel-size 0.1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr(": surface (no velocity grids: method 'membrane' is no VFSD method: it has no "
                               "velocity field) (h = 0.1;"));
  r = run_vfsd("metrics " + deformed.string() + " " + deformed.string() + " --no-field --metrics volume --export-vdb " +
               m.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr(": surface (no velocity grids: no --scenario"));

  for (const std::string bad : {"deform " + scenario + " --export-vdb " + (temp_dir() / "v.ply").string(),
                                "metrics builtin:cylinder builtin:cylinder --export-vdb " + (temp_dir() / "x").string()}) {
    r = run_vfsd(bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_THAT(r.out, HasSubstr("--export-vdb '")) << bad;
    EXPECT_THAT(r.out, HasSubstr("must end in .vdb")) << bad;
  }
  r = run_vfsd("deform " + scenario + " --export-vdb " + (temp_dir() / "tiny.vdb").string() + " --vdb-voxel-size 1e-4");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("above max_voxels"));
  EXPECT_FALSE(fs::exists(temp_dir() / "tiny.vdb"));
}

TEST(Cli, MissingScenarioFileExitsTwoNamingIt) {
  const CliRun r = run_vfsd("deform /nonexistent/scenario.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("/nonexistent/scenario.json"));
}

TEST(Cli, UnknownKeyExitsTwoNamingIt) {
  std::string text = cylinder(3.4, 0.6);
  text.insert(text.size() - 1, R"(,"colour":"red")");
  const fs::path s = write("unknown_key.json", text);
  const CliRun r = run_vfsd("deform " + s.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("colour"));
}

TEST(Cli, TouchingTubesExitTwoAndWriteNothing) {
  const fs::path s = write("touching.json", cylinder(3.0, 1.0));
  const fs::path mesh = temp_dir() / "touching.off";
  const CliRun r = run_vfsd("deform " + s.string() + " -o " + mesh.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("touch"));
  EXPECT_FALSE(fs::exists(mesh));
}

TEST(Cli, BadOutputExtensionAndUnknownMethodExitTwo) {
  const std::string s = scenario_dir() + "box_bend90.json";
  CliRun r = run_vfsd("deform " + s + " -o " + (temp_dir() / "x.xyz").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("x.xyz"));
  r = run_vfsd("deform " + s + " --method nosuch");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("nosuch"));
}

TEST(Cli, OutputsOverAnInputOrEachOtherExitTwoAndWriteNothing) {
  // The rest mesh as a file (the identity writes it), and a scenario that reads it.
  const fs::path rest = temp_dir() / "rest_of_own.off";
  fs::remove(rest);
  ASSERT_EQ(run_vfsd("deform " + write("own_builtin.json", cylinder(3.4, 0.6)).string() + " -a 0 -q -o " +
                     rest.string()).code, 0);
  std::string text = cylinder(3.4, 0.6);
  const auto at = text.find("\"mesh\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(',', at) - at, "\"mesh\": \"" + rest.string() + "\"");
  const fs::path s = write("own_file.json", text);
  const auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string before = bytes(rest);
  CliRun r = run_vfsd("deform " + s.string() + " -o " + rest.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("the same file as the scenario's mesh"));
  EXPECT_EQ(bytes(rest), before);  // the rest mesh is not overwritten
  const fs::path same = temp_dir() / "same_out.off";
  fs::remove(same);
  r = run_vfsd("deform " + s.string() + " -o " + same.string() + " -r " + (temp_dir() / "." / "same_out.off").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--report"));
  EXPECT_FALSE(fs::exists(same));
  r = run_vfsd("metrics " + rest.string() + " " + rest.string() + " -o " + rest.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--json"));
  EXPECT_EQ(bytes(rest), before);
}

TEST(Cli, ContradictoryOrIgnoredOptionsExitTwo) {
  // Each was accepted with exit 0 and did nothing, or not what it said.
  const std::string s = scenario_dir() + "box_bend90.json";
  CliRun r = run_vfsd("deform " + s + " --precision half");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--precision"));
  r = run_vfsd("deform " + s + " --precision double");  // the CPU backend is double anyway
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--precision: only for the glsl backend"));
  r = run_vfsd("deform " + s + " -m membrane --backend glsl");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--backend: method 'membrane' has no backend"));
  r = run_vfsd("deform " + s + " --space-map");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--space-map: only with --field-distortion"));
  const std::string mesh = "'builtin:cylinder?segments=8&rings=4'";
  r = run_vfsd("metrics " + mesh + " " + mesh + " --no-field --metrics volume,field_distortion");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--no-field and --metrics field_distortion"));
  const fs::path out = temp_dir() / "merge_and_shard";
  r = run_vfsd("experiment " + std::string(VFSD_SOURCE_DIR) + "/experiments/comparison.json -o " + out.string() +
               " --merge " + (temp_dir() / "some_shard").string() + " --shard 1/2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--merge and --shard"));
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, StepsReachTheKelvinletAndBadStepsExitTwo) {
  const std::string s = scenario_dir() + "box_bend90.json";
  const fs::path report = temp_dir() / "kelvinlet.json";
  CliRun r = run_vfsd("deform " + s + " --method kelvinlet --steps 4 -q --metrics regions --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(report);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_THAT(ss.str(), HasSubstr(R"("kelvinlet_steps": "4")"));
  r = run_vfsd("deform " + s + " --method kelvinlet --steps 200000");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("steps"));
  EXPECT_EQ(run_vfsd("deform " + s + " --steps -1").code, 2);
}

TEST(Cli, RegionsCsvHasOneRowPerVertex) {
  const fs::path csv = temp_dir() / "labels.csv";
  const CliRun r = run_vfsd("regions " + write("regions.json", cylinder(3.4, 0.6)).string() + " -o " + csv.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(csv);
  std::string line;
  int rows = 0;
  std::getline(in, line);
  EXPECT_EQ(line, "vertex,label");
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 32 * 41 + 2 * (1 + 32 * 9));  // builtin:cylinder 32×40 with 9 cap rings
}

TEST(Cli, InfoReportsBuiltinMesh) {
  const CliRun r = run_vfsd("info 'builtin:box?nx=2&ny=2&nz=2'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("vertices              26"));
  EXPECT_THAT(r.out, HasSubstr("closed                yes"));
  EXPECT_EQ(run_vfsd("info 'builtin:nosuch'").code, 2);
}

}  // namespace

// The tool re-executes itself once with glibc.malloc.hugetlb=1 and OPENBLAS_NUM_THREADS=1
// (core/process_environment.h), also when other tunables are set: the experiment summary records both,
// VFSD_HUGE_PAGES=0 keeps the huge pages off, a user's OPENBLAS_NUM_THREADS is kept, and the deformed mesh
// is the same either way.
TEST(Cli, ProcessEnvironmentIsRecordedAndChangesNoResult) {
  const fs::path scenario = write("hp_scenario.json", cylinder(3.4, 0.6));
  const fs::path spec =
      write("hp_experiment.json", R"({"name":"hp","scenarios":[{"file":")" + scenario.string() +
                                      R"("}],"methods":["vfsd"],"amounts":[1.0],"repetitions":1,"output":"x"})");
  struct Case {
    std::string env, summary_has;
  };
#if defined(__SANITIZE_ADDRESS__)
  const std::string on_by_default = "malloc huge pages off";  // ASan's allocator: no re-exec
#else
  const std::string on_by_default = "malloc huge pages on";
#endif
  int run = 0;
  for (const Case& c : {Case{"env -u GLIBC_TUNABLES -u VFSD_HUGE_PAGES", on_by_default},
                        Case{"env -u VFSD_HUGE_PAGES GLIBC_TUNABLES=glibc.malloc.check=0", on_by_default},
                        Case{"env -u GLIBC_TUNABLES VFSD_HUGE_PAGES=0", "malloc huge pages off"},
                        Case{"env -u OPENBLAS_NUM_THREADS", "OPENBLAS_NUM_THREADS 1."},
                        Case{"env -u OPENBLAS_NUM_THREADS VFSD_HUGE_PAGES=0", "malloc huge pages off, OPENBLAS_NUM_THREADS 1."},
                        Case{"env OPENBLAS_NUM_THREADS=2", "OPENBLAS_NUM_THREADS 2."}}) {
    const fs::path dir = temp_dir() / ("hp_" + std::to_string(run++));
    fs::remove_all(dir);
    const std::string cmd =
        c.env + " " + VFSD_BINARY + " experiment " + spec.string() + " -o " + dir.string() + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    std::array<char, 4096> buf{};
    std::string out;
    for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
    const int status = ::pclose(p);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << c.env << ": " << out;
    std::ifstream in(dir / "summary.md");
    const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THAT(summary, HasSubstr(c.summary_has)) << c.env;
  }
  const fs::path on = temp_dir() / "hp_on.off", off = temp_dir() / "hp_off.off";
  const std::string deform = " deform " + scenario.string() + " -q -o ";
  ASSERT_EQ(std::system(("env -u VFSD_HUGE_PAGES " + std::string(VFSD_BINARY) + deform + on.string()).c_str()), 0);
  ASSERT_EQ(std::system(("env VFSD_HUGE_PAGES=0 OPENBLAS_NUM_THREADS=2 " + std::string(VFSD_BINARY) + deform + off.string()).c_str()), 0);
  std::ifstream a(on, std::ios::binary), b(off, std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string sb((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb);
}

// `vfsd compare`: a one-scenario experiment on the runner; a table, the runner's records and CSV, and
// one mesh per cell that passed.
TEST(Cli, CompareRunsEveryMethodThroughTheRunner) {
  const fs::path s = write("compare.json", cylinder(3.4, 0.6));
  const fs::path dir = temp_dir() / "compare_out";
  const CliRun r = run_vfsd("compare " + s.string() + " --methods vfsd,membrane --amounts 0.5,1 -j 1 -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("volume_change_pct"));
  EXPECT_THAT(r.out, HasSubstr("handle_rigidity_error"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("FAILED")));
  for (const char* f : {"vfsd_0.5.off", "vfsd_1.off", "membrane_0.5.off", "membrane_1.off", "cells.csv", "summary.md"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream csv(dir / "cells.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + 4);  // header and one row per (method, amount)
  int records = 0;
  for (const auto& e : fs::directory_iterator(dir / "cells")) records += e.path().extension() == ".json";
  EXPECT_EQ(records, 4);
  // Running again into the same folder is refused (the runner's rule) unless --resume, which finds
  // every cell done.
  const std::string again = "compare " + s.string() + " --methods vfsd,membrane --amounts 0.5,1 -o " + dir.string();
  const CliRun refused = run_vfsd(again);
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_THAT(refused.out, HasSubstr("--resume"));
  EXPECT_EQ(run_vfsd(again + " --resume").code, 0);
}

TEST(Cli, CompareRefusesBadInputBeforeAnyWork) {
  const fs::path s = write("compare_bad.json", cylinder(3.4, 0.6));
  const fs::path dir = temp_dir() / "compare_bad_out";
  CliRun r = run_vfsd("compare " + s.string() + " --methods vfsd,nosuch -o " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("nosuch"));
  r = run_vfsd("compare " + s.string() + " --metrics volume,volumes -o " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("unknown metric 'volumes'"));
  r = run_vfsd("compare " + (temp_dir() / "missing.json").string() + " -o " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("missing.json"));
  EXPECT_FALSE(fs::exists(dir));
}

// A negative thread count is refused in one short line (CLI11's own range message printed DBL_MAX in
// full, some 300 digits).
TEST(Cli, NegativeThreadsAreRefusedInOneShortLine) {
  for (const std::string& cmd : {std::string("experiment x.json -j -1"), std::string("compare x.json -o y -j -1"),
                                 std::string("regress x.json -j -1")}) {
    const CliRun r = run_vfsd(cmd);
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_THAT(r.out, HasSubstr("--threads: must be >= 0, got -1")) << cmd;
    EXPECT_LT(r.out.size(), 120u) << r.out;
  }
}

// Lists the experiment parser refuses: a repeated amount or method (their cells would overwrite each
// other's mesh or run twice) and an empty list (`--amounts ''` was read as λ = 0), before any work.
TEST(Cli, CompareRefusesDuplicateAndEmptyLists) {
  const fs::path s = write("compare_dup.json", cylinder(3.4, 0.6));
  const fs::path dir = temp_dir() / "compare_dup_out";
  CliRun r = run_vfsd("compare " + s.string() + " --methods rigid-handle --amounts 0.5,0.5 -o " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--amounts: duplicate amount 0.5"));
  r = run_vfsd("compare " + s.string() + " --methods vfsd,vfsd --amounts 1 -o " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--methods: duplicate method 'vfsd'"));
  r = run_vfsd("compare " + s.string() + " --methods kelvinlet,kelvinlets --amounts 1 -o " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;  // an alias is the same method
  EXPECT_THAT(r.out, HasSubstr("--methods: duplicate method 'kelvinlet'"));
  r = run_vfsd("compare " + s.string() + " --methods rigid-handle --amounts '' -o " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--amounts: empty value"));
  EXPECT_FALSE(fs::exists(dir));
}

// A failing cell (tubes that touch during the motion) is a row with its error and exit code 1.
TEST(Cli, CompareReportsFailedCellsAndExitsOne) {
  const fs::path s = write("compare_touch.json", cylinder(3.0, 1.0));
  const fs::path dir = temp_dir() / "compare_touch_out";
  const CliRun r = run_vfsd("compare " + s.string() + " --methods vfsd,membrane --amounts 1 -o " + dir.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("FAILED"));
  EXPECT_THAT(r.out, HasSubstr("touch"));
  EXPECT_FALSE(fs::exists(dir / "vfsd_1.off"));
  EXPECT_TRUE(fs::exists(dir / "membrane_1.off"));
}
