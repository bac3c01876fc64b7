#pragma once
/// \file shapes.h
/// The paper's procedural shapes, each with a resolution parameter. They are built by the `builtin:`
/// generators of src/mesh/builtin.h, so every shape is also reachable as a `builtin:` spec.

#include <string>
#include <vector>

#include "mesh/builtin.h"
#include "mesh/mesh.h"

namespace vfsd::datasets {

/// The paper's box: an elongated, evenly tessellated bar 0.94 × 1.08 × 4.18 with cell size 0.02/resolution.
/// resolution 1 gives 47 × 54 × 209 divisions: 2(ab + bc + ca) + 2 = 47,296 vertices exactly (Table 1).
BoxSettings paper_box_settings(double resolution = 1.0);

/// Comb of Fig. 5: spine 4 × 0.5 × 0.2 with 0.1-wide teeth of length 1, `resolution` cells per unit.
CombSettings comb_settings(int resolution = 40);

/// Capped cylinder "leg": radius 1, length 8; `segments` around. 140 gives 30,942 vertices (the paper's
/// leg has 31,014).
CylinderSettings leg_settings(int segments = 140);

/// Finger-like capsule: radius 0.5, cylindrical part 3; `segments` around. 44 gives 2,774 vertices (the
/// paper's finger has 2,725).
CapsuleSettings finger_settings(int segments = 44);

/// The `builtin:` spec strings of the same shapes.
std::string builtin_spec(const BoxSettings& s);
std::string builtin_spec(const CombSettings& s);
std::string builtin_spec(const CylinderSettings& s);
std::string builtin_spec(const CapsuleSettings& s);

struct NamedShape {
  std::string name;         ///< file stem: paper_box, comb, leg, finger
  std::string builtin;      ///< equivalent builtin: spec
  Mesh mesh;
};

/// All four at their default resolutions (`scale` multiplies every resolution parameter).
std::vector<NamedShape> paper_shapes(double scale = 1.0);

}  // namespace vfsd::datasets
