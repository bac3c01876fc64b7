#pragma once
// Shared helpers of the reliability suite: a scalable cylinder scenario, running the `vfsd` binary, and
// checks that every number of a result is finite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_run.h"
#include "deform/vfsd_deformer.h"
#include "scenario/paper_cylinder.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace vfsd::reliability {

namespace fs = std::filesystem;

/// The paper-style cylinder (R = 1, height 4, two octagon rings) with every length multiplied by `scale`.
struct CylinderScenario {
  double scale = 1.0;
  int segments = 32, rings = 40;
  double z_inner = 3.4, z_outer = 0.6;
  double t_inner = 0.1, t_outer = 0.1;
  std::vector<Eigen::Vector3d> inner_points, outer_points;  ///< unscaled; default: octagons at z_inner, z_outer
  Eigen::Vector3d knob{0, 0, 4}, joint{0, 0, 2};
  /// "rotate" (axis, angle_deg), "translate" (offset, unscaled), "twist" (angle_deg).
  std::string motion = "rotate";
  Eigen::Vector3d axis{1, 0, 0};
  double angle_deg = 90;
  Eigen::Vector3d offset{0, 0, 0};
  std::string integration = R"({"method":"dopri5","tolerance":1e-7})";
};

inline std::string json_vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << v.x() << "," << v.y() << "," << v.z() << "]";
  return os.str();
}

/// The library's paper cylinder (scenario/paper_cylinder.h) with the motion given by fields.
inline std::string cylinder_json(const CylinderScenario& c) {
  PaperCylinder p;
  p.scale = c.scale;
  p.segments = c.segments;
  p.rings = c.rings;
  p.z_inner = c.z_inner;
  p.z_outer = c.z_outer;
  p.t_inner = c.t_inner;
  p.t_outer = c.t_outer;
  p.inner_points = c.inner_points;
  p.outer_points = c.outer_points;
  p.knob = c.knob;
  p.joint = c.joint;
  std::ostringstream motion;
  motion.precision(17);
  if (c.motion == "rotate")
    motion << R"({"type":"rotate","axis":)" << json_vec(c.axis) << R"(,"angle_deg":)" << c.angle_deg << "}";
  else if (c.motion == "translate")
    motion << R"({"type":"translate","offset":)" << json_vec(c.scale * c.offset) << "}";
  else
    motion << R"({"type":"twist","angle_deg":)" << c.angle_deg << "}";
  p.motion = motion.str();
  p.integration = c.integration;
  return paper_cylinder_json(p);
}

inline std::shared_ptr<Problem> cylinder_problem(const CylinderScenario& c) {
  return build_problem(parse_scenario(cylinder_json(c), ""));
}

inline double volume_change(const Problem& p, const Positions& x) {
  const double v0 = signed_volume(p.rest.V, p.rest.F);
  return (signed_volume(x, p.rest.F) - v0) / v0;
}

// ---- the `vfsd` binary -----------------------------------------------------------------------------

using CliRun = cli::CliRun;

/// Runs `vfsd ARGS` (tests/apps/cli_run.h; a signal death gives 128 + the signal number).
inline CliRun run_vfsd(const std::string& args) { return cli::vfsd(args); }

/// A fresh folder per test process (removed by the OS's temp cleaning, not by the tests: outputs stay
/// for inspection after a failure).
inline fs::path temp_dir() {
  static const fs::path d = [] {
    auto p = fs::temp_directory_path() / ("vfsd_reliability_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

inline fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline std::string bad_dir() { return std::string(VFSD_TEST_DATA_DIR) + "/bad/"; }

/// Every number in `j` is finite (a parsed file cannot hold NaN; this guards in-memory reports).
inline bool all_numbers_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& v : j) if (!all_numbers_finite(v)) return false;
  return true;
}

/// Every coordinate of an OFF file written by the tool is a finite number.
inline bool off_file_is_finite(const fs::path& p) {
  std::ifstream in(p);
  std::string magic;
  long nv = 0, nf = 0, ne = 0;
  if (!(in >> magic >> nv >> nf >> ne) || magic != "OFF") return false;
  for (long i = 0; i < 3 * nv; ++i) {
    std::string tok;
    if (!(in >> tok)) return false;
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (*end != '\0' || !std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace vfsd::reliability
