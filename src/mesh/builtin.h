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

/// Closed capsule (a cylinder with hemispherical caps, the paper's "finger") along +z from z = 0 to
/// z = length + 2·radius. Rows of latitude are spaced like the circumference (2πR/segments).
struct CapsuleSettings {
  double radius = 0.5;   ///< radius of the cylinder and of both hemispheres
  double length = 3.0;   ///< length of the cylindrical part (≥ 0)
  int segments = 32;     ///< vertices around the circumference (≥ 3)
};
Mesh make_capsule(const CapsuleSettings& settings);

/// Closed comb (Fig. 5 of the paper): a spine bar [0,length]×[0,spine_height]×[0,thickness] with thin
/// teeth hanging from it in −y, built as the surface of a union of lattice cells of size
/// 1/resolution (an evenly tessellated quad grid split into triangles; manifold, outward oriented).
/// Lengths are rounded to whole cells; every tooth and gap is at least one cell.
struct CombSettings {
  double length = 4.0;         ///< spine length along x
  double spine_height = 0.5;   ///< spine extent along y
  double thickness = 0.2;      ///< extent along z (spine and teeth)
  double tooth_length = 1.0;   ///< teeth extent below the spine (−y)
  double tooth_width = 0.1;    ///< tooth extent along x
  double tooth_gap = 0.1;      ///< gap between teeth along x
  double margin = 0.2;         ///< toothless spine at both ends along x
  int resolution = 40;         ///< lattice cells per unit length (≥ 1)
};
Mesh make_comb(const CombSettings& settings);

/// True if `spec` starts with "builtin:".
bool is_builtin_spec(const std::string& spec);

/// Builds the mesh named by `spec`, e.g. "builtin:cylinder?segments=32&rings=40". Names: cylinder, box,
/// capsule (keys radius, length, segments), comb (keys of CombSettings).
/// \throw InvalidInput naming the spec for an unknown name, an unknown key or a bad value.
Mesh make_builtin_mesh(const std::string& spec);

/// The checks of make_builtin_mesh (name, keys, values, size limit) without building the mesh, so a
/// sweep can refuse a bad spec up front at no cost. \throw InvalidInput as make_builtin_mesh.
void check_builtin_spec(const std::string& spec);

}  // namespace vfsd
