#pragma once
/// \file validate.h
/// Mesh validation: hard errors for unusable meshes, a report for the questionable ones.

#include <string>

#include "mesh/mesh.h"

namespace vfsd {

/// Throws InvalidInput, naming `what` (usually the file name), if the mesh is empty (no vertices or
/// no faces), has a non-finite coordinate (reports the first vertex index), or a face index outside
/// [0, #V) or a face that repeats a vertex index.
void validate_mesh(const Mesh& mesh, const std::string& what);

/// Quality report of a mesh that passed validate_mesh.
struct MeshReport {
  int vertices = 0;
  int faces = 0;
  int degenerate_faces = 0;        ///< faces with area below 1e-14 × bbox diagonal²
  int boundary_edges = 0;          ///< edges with exactly one incident face
  int non_manifold_edges = 0;      ///< edges with more than two incident faces
  int non_manifold_vertices = 0;   ///< vertices whose incident faces form more than one fan
  int isolated_vertices = 0;       ///< vertices referenced by no face
  int components = 0;              ///< connected components over faces
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
};

/// Computes the report. \pre validate_mesh passed.
MeshReport analyze_mesh(const Mesh& mesh);

}  // namespace vfsd
