#pragma once
/// \file scaling_series.h
/// A size series for scaling experiments: a coarse closed base mesh refined by CGAL's Loop
/// subdivision (about 4× the vertices per level) up to about 1M vertices.

#include <filesystem>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd::datasets {

struct SeriesLevel {
  int level = 0;
  std::string file;   ///< file name written (e.g. capsule_L3.off)
  int vertices = 0;
  int faces = 0;
};

/// Base capsule (radius 0.5, length 3, 52 segments: 3,902 vertices) subdivided 0..levels times;
/// level 4 has 998,402 vertices. Writes DIR/capsule_L<k>.off and DIR/series.md.
std::vector<SeriesLevel> write_capsule_series(const std::filesystem::path& dir, int levels = 4);

}  // namespace vfsd::datasets
