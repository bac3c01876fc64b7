#pragma once
/// \file generator_spec.h
/// The small JSON spec from which one scenario is generated (datasets_gen/specs/*.json):
///
///   { "name": "fig4_box_bend", "figure": "Fig. 4", "description": "...",
///     "mesh": "meshes/paper_box.off"            (relative to the datasets root) or "builtin:...",
///     "inner": { "plane": {"point": [..], "normal": [..]},   normal points to the handle side
///                "seed": [..] (default: plane point), "points": 16, "threshold_ratio": 0.1 (optional),
///                "weight": 1.0 },
///     "outer": { same },
///     "threshold_factor": 1.5, "max_ratio": 0.15, "min_ratio": 0.04, "refine": true,
///     "refine_to_vertices": N                    (optional: split every long edge first, shape kept,
///                                                 until the mesh has N vertices; refine_to_size.h),
///     "max_seed_distance": 0.05                  (× bbox diagonal),
///     "knob": [..] (optional; default: farthest handle-side vertex from the inner loop along its normal),
///     "joint": {"between": f} | {"inner_centroid": true} | [x, y, z]  (default inner_centroid;
///              between: outer centroid + f (inner centroid − outer centroid)),
///     "joint_offset": [..] (optional),
///     "motion": { the scenario's motion object, copied verbatim },
///     "integration": { the scenario's integration object (optional) } }
///
/// Unknown keys are an error.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>

namespace vfsd::datasets {

struct PlacementSpec {
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();
  std::optional<Eigen::Vector3d> seed;
  int points = 16;
  std::optional<double> threshold_ratio;
  double weight = 1.0;
};

enum class JointMode { InnerCentroid, Between, Point };

struct GeneratorSpec {
  std::string name, figure, description;
  std::string mesh;
  PlacementSpec inner, outer;
  double threshold_factor = 1.5;
  double max_ratio = 0.15;
  double min_ratio = 0.04;
  bool refine = true;
  int refine_to_vertices = 0;  ///< 0: the mesh as given; else refine_to_size's target (before placement)
  double max_seed_distance = 0.05;
  std::optional<Eigen::Vector3d> knob;
  JointMode joint_mode = JointMode::InnerCentroid;
  double joint_fraction = 0.5;
  Eigen::Vector3d joint_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_offset = Eigen::Vector3d::Zero();
  std::string motion_json;                          ///< verbatim JSON object
  std::string integration_json = R"({"method":"dopri5","tolerance":1e-07})";
  std::filesystem::path source;                     ///< the spec file (for messages)

  /// "spec NAME (FILE)" for messages.
  std::string label() const;
};

/// \throw InvalidInput "SPEC: key 'x': problem".
GeneratorSpec parse_generator_spec(const std::string& json_text, const std::filesystem::path& source);
GeneratorSpec load_generator_spec(const std::filesystem::path& path);

}  // namespace vfsd::datasets
