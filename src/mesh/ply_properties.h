#pragma once
/// \file ply_properties.h
/// A triangle mesh as binary little-endian PLY with named scalar properties per vertex and per face
/// (MeshLab and ParaView colour by any of them; docs/design.md "PLY quantities"). Written by the
/// testbed's own writer (no CGAL): x, y, z as double, then the vertex properties in order; the face
/// list as `uchar int vertex_indices`, then the face properties in order.
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

/// The PLY scalar types the writer emits (PLY names "uchar", "int", "float", "double").
enum class PlyType { UChar, Int, Float, Double };

/// "uchar", "int", "float" or "double".
const char* ply_type_name(PlyType type);

/// One named scalar per element. Values are held as double and converted on writing: integer types
/// must hold integers in their range, Float must fit a float.
struct PlyProperty {
  std::string name;            ///< [A-Za-z_][A-Za-z0-9_]*, not x/y/z/vertex_indices, unique per element
  PlyType type = PlyType::Float;
  std::vector<double> values;  ///< one per vertex (or face)
};

/// Writes `mesh` with the given properties atomically (core/atomic_file).
/// \throw InvalidInput naming the file and the property for a bad name, a duplicate, a value count that
///        is not #V (#F), a non-finite value, a value out of its type's range or a non-integer for an
///        integer type, and for non-finite coordinates or out-of-range face indices; IoError on write
///        failure. Nothing is written then.
void write_ply_with_properties(const std::filesystem::path& path, const Mesh& mesh,
                               const std::vector<PlyProperty>& vertex_properties,
                               const std::vector<PlyProperty>& face_properties);

}  // namespace vfsd
