#pragma once
/// \file scenario_generator.h
/// Generator spec + rest mesh → a scenario (docs/design.md format) whose boundary polygons lie on the
/// surface, with thresholds from the local edge length kept thin against the loop, the rest mesh
/// refined near a boundary where it is too coarse for both, knob and joint placed from the same
/// description. The result is validated: classification (no leaks) and the tube pre-flight check.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "datasets_gen/generator_spec.h"
#include "mesh/mesh.h"

namespace vfsd::datasets {

struct GeneratedBoundary {
  std::vector<Eigen::Vector3d> points;  ///< the polygon (on the surface)
  int section_points = 0;               ///< points of the plane-section loop it was resampled from
  double seed_distance = 0.0;           ///< seed → chosen loop
  double radius = 0.0;                  ///< mean distance of the polygon points from their barycentre
  double edge_length = 0.0;             ///< local edge length (after refinement)
  double edge_length_rest = 0.0;        ///< local edge length on the unrefined mesh
  double threshold = 0.0;               ///< t
  double fatness = 0.0;                 ///< t / radius
  double sag = 0.0;                     ///< largest distance of a chord point from the section loop
  bool refined = false;                 ///< the mesh was refined around this loop
};

struct GeneratedScenario {
  std::string name;
  std::string json;               ///< the scenario file's text
  Mesh mesh;                      ///< the (possibly refined) rest mesh the scenario uses
  bool refined = false;           ///< mesh differs from the input (write it and use refined_mesh_field)
  int rest_vertices = 0;          ///< vertices of the input mesh
  GeneratedBoundary inner, outer;
  Eigen::Vector3d knob = Eigen::Vector3d::Zero(), joint = Eigen::Vector3d::Zero();
  std::array<int, 5> region_counts{};  ///< handle, inner_band, support, outer_band, fixed
  double preflight_gap = 0.0;          ///< smallest inner–outer polygon distance over the motion

  /// One JSON object with the numbers above (for datasets/scenarios/generated.json).
  std::string summary_json() const;
};

/// \param mesh_field  the scenario's "mesh" value when the mesh is not refined
/// \param refined_mesh_field  the value when it is (the caller writes `mesh` there)
/// \throw InvalidInput starting with spec.label() and saying why: the slice misses the mesh, the seed
///        is far from any loop, the band is too thin for the mesh resolution (refine off), the mesh is
///        still too coarse after refinement, no handle side, classification or pre-flight failures.
GeneratedScenario generate_scenario(const GeneratorSpec& spec, const Mesh& rest, const std::string& mesh_field,
                                    const std::string& refined_mesh_field);

}  // namespace vfsd::datasets
