#pragma once
/// \file scenario.h
/// The JSON scenario file of docs/design.md: one deformation problem, parsed strictly (unknown keys,
/// wrong types, missing fields and out-of-range values are InvalidInput naming the key).

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "deform/refine_settings.h"  // plain struct, no link dependency

namespace vfsd {

/// One implicit boundary: a closed polygon (last point joins the first) with its tube threshold.
struct BoundarySpec {
  std::vector<Eigen::Vector3d> points;  ///< ≥ 3 points
  double threshold = 0.0;               ///< the paper's t: tube is d(x) ≤ t (> 0)
  double weight = 1.0;                  ///< the paper's user factor on the IDW weight (> 0)
};

enum class MotionType { Rotate, Translate, Twist };

/// The handle motion as written in the file; deform/controls.h turns it into a RigidMotion.
struct MotionSpec {
  MotionType type = MotionType::Rotate;
  std::optional<Eigen::Vector3d> axis;      ///< rotate: rotation axis (with angle_deg)
  std::optional<double> angle_deg;          ///< rotate / twist: angle in degrees
  std::optional<Eigen::Vector3d> offset;    ///< translate: displacement
  std::optional<Eigen::Vector3d> knob_to;   ///< rotate / translate: dragged knob position
  bool quadratic_twist = false;             ///< twist: use the quadratic twist field on the support
};

enum class IntegratorType { Dopri5, Rk4 };

/// The smallest "integration.tolerance" a scenario may ask for (relative to the diagonal).
inline constexpr double kMinTolerance = 1e-15;

struct IntegrationSpec {
  IntegratorType method = IntegratorType::Dopri5;
  double tolerance = 1e-7;   ///< DOPRI5 absolute tolerance relative to the bbox diagonal
  int steps = 50;            ///< RK4 fixed step count
  /// DOPRI5 first and largest step in t ∈ [0, 1] ("integration.h_initial", "integration.h_max"; defaults
  /// 0.1 and 0.25 as IntegratorSettings). On smooth real-mesh supports nearly every path line takes the
  /// 5 steps these allow; larger ones cut the evaluations there (docs/method.md §4h).
  double h_initial = 0.1;
  double h_max = 0.25;
};

struct Scenario {
  std::string name;
  std::string mesh;                       ///< resolved file path, or a "builtin:..." spec
  std::filesystem::path source;           ///< the scenario file (empty when built in code)
  int k = 2;                              ///< exponent of the polygon distance (Eq. 6), ≥ 1
  BoundarySpec inner, outer;
  /// "boundaries.central": a third, central boundary between inner and outer (docs/method.md §4j), given
  /// like inner and outer; or the string "auto" (central_auto): placed halfway by plane slicing where
  /// the caller can slice (vfsd deform; datasets_gen/central_placement.h).
  std::optional<BoundarySpec> central;
  bool central_auto = false;
  /// "boundaries.central_fraction": the central tube's share α ∈ (0, 1) of the motion (docs/method.md
  /// §4j); unset: chosen per problem by the pre-flight margins of both stages.
  std::optional<double> central_fraction;
  Eigen::Vector3d knob = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> joint;   ///< rotation centre; required by rotate and twist
  MotionSpec motion;
  IntegrationSpec integration;
  /// "refine": {"epsilon", "max_vertices", "relative", "normal_angle_deg", "noise_factor",
  /// "split_deformed"} (all optional, defaults of
  /// RefineSettings): flow-adaptive refinement for `vfsd deform` and vfsd-refined (docs/design.md).
  std::optional<RefineSettings> refine;
};

/// Parses scenario JSON text. `source` names the file in messages and anchors relative mesh paths.
/// \throw InvalidInput "FILE: key 'a.b': problem" for every malformed or invalid field.
Scenario parse_scenario(const std::string& json_text, const std::filesystem::path& source);

/// Reads and parses a scenario file. \throw IoError if unreadable, InvalidInput if malformed.
Scenario load_scenario(const std::filesystem::path& path);

/// Serialises a scenario back to JSON text (round-trips through parse_scenario). A mesh path that was
/// resolved against `scenario.source`'s folder is written relative to that folder again, so
/// parse_scenario(scenario_to_json(s), s.source) reproduces `s`; builtin specs and absolute paths are
/// written as they are.
std::string scenario_to_json(const Scenario& scenario);

}  // namespace vfsd
