#pragma once
/// \file io.h
/// Mesh files through CGAL's IO (OFF, OBJ, PLY, STL) behind a plain interface, and load_mesh, which also
/// accepts builtin: specs. CGAL stays in io.cpp.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

/// Reads a polygon mesh; polygons with more than three corners are triangulated (fan, after checking
/// planarity is not required). The format is chosen by the extension (.off .obj .ply .stl, any case).
/// \throw IoError when the file is missing or unreadable;
///        InvalidInput (message names the file) for an unknown extension, a malformed file, an empty
///        mesh, non-finite coordinates or out-of-range indices.
Mesh read_mesh(const std::filesystem::path& path);

/// The one loader of a mesh named on a command line or in a scenario: a `builtin:NAME?...` spec
/// (make_builtin_mesh, mesh/builtin.h) or else a mesh file (read_mesh).
/// \throw InvalidInput naming `spec` for a bad builtin spec or a bad file; IoError for a missing file.
Mesh load_mesh(const std::string& spec);

/// Writes `mesh` atomically with 17 significant digits, keeping the vertex order. Format by extension.
/// \throw InvalidInput for an unknown extension or non-finite coordinates; IoError on write failure.
void write_mesh(const std::filesystem::path& path, const Mesh& mesh);

/// Writes positions/faces with per-vertex RGB colours (0..255) as an ASCII PLY, atomically.
void write_colored_ply(const std::filesystem::path& path, const Mesh& mesh,
                       const std::vector<std::array<unsigned char, 3>>& vertex_colors);

/// True if the extension names a supported mesh format.
bool is_supported_mesh_extension(const std::filesystem::path& path);

}  // namespace vfsd
