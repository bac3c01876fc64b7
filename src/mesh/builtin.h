#pragma once
/// \file builtin.h
/// Procedural meshes addressed as `builtin:NAME?key=value&...` so tests and demos need no files.

#include <map>
#include <string>

#include "mesh/mesh.h"

namespace vfsd {

/// Closed, capped cylinder along +z from z = 0 to z = height, centred on the z axis.
struct CylinderSettings {
  double radius = 1.0;   ///< cylinder radius R
  double height = 4.0;   ///< length along z
  int segments = 64;     ///< vertices around the circumference (≥ 3)
  int rings = 80;        ///< edge rows along z (≥ 1); row spacing height/rings
  /// Concentric rings per cap (≥ 0) in addition to the centre vertex; -1 picks
  /// round(radius / (height/rings)) - 1 so cap edges match the side spacing.
  int cap_rings = -1;
};
Mesh make_cylinder(const CylinderSettings& settings);

/// Closed box [0,sx]×[0,sy]×[0,sz] with an even grid on every face (the paper's bending bar).
struct BoxSettings {
  double size_x = 1.0, size_y = 1.0, size_z = 4.0;  ///< extents
  int nx = 16, ny = 16, nz = 64;                     ///< divisions along each axis (≥ 1)
};
Mesh make_box(const BoxSettings& settings);

/// True if `spec` starts with "builtin:".
bool is_builtin_spec(const std::string& spec);

/// Builds the mesh named by `spec`, e.g. "builtin:cylinder?segments=32&rings=40".
/// \throw InvalidInput naming the spec for an unknown name, an unknown key or a bad value.
Mesh make_builtin_mesh(const std::string& spec);

}  // namespace vfsd
