#pragma once
/// \file real_meshes.h
/// CGAL's data meshes (Debian package libcgal-demo, /usr/share/doc/libcgal-demo/data.tar.gz →
/// data/meshes/*.off): import, check (mesh_checks.h), fix orientation, write, and report.

#include <filesystem>
#include <string>
#include <vector>

#include "datasets_gen/mesh_checks.h"

namespace vfsd::datasets {

/// The meshes the datasets use (file stems in data/meshes/).
const std::vector<std::string>& cgal_demo_mesh_names();

/// Where Debian puts the archive; empty if libcgal-demo is not installed.
std::filesystem::path cgal_demo_archive();

struct ImportedMesh {
  std::string name;
  MeshCheck rest;          ///< as shipped
  bool flipped = false;    ///< orientation was reversed
  MeshCheck fixed;         ///< after the fix (what is written)
};

/// Reads SRC_DIR/NAME.off, checks, fixes orientation, writes OUT_DIR/NAME.off.
ImportedMesh import_mesh(const std::filesystem::path& src_dir, const std::string& name,
                         const std::filesystem::path& out_dir);

/// report.md and report.json in `out_dir`.
void write_mesh_report(const std::vector<ImportedMesh>& meshes, const std::filesystem::path& out_dir);

}  // namespace vfsd::datasets
