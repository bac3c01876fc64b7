#pragma once
/// \file scene_coloring.h
/// The per-vertex colours of a scene: the region palette (a scenario's labels) or a heat map of a
/// quantity of the deformation (render/quantities.h) with its colour bar. The default heat-map
/// range is robust (percentiles of the data), so a few collapsed triangles saturate instead of
/// washing out the whole map.

#include <optional>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/quantities.h"
#include "render/scene.h"
#include "render/scene_input.h"

namespace vfsd::render {

/// What the vertex colours show.
enum class ColorBy { Auto, Labels, Distortion, Area, Displacement, None };

/// "auto", "labels", "distortion", "area", "displacement", "none".
const char* color_by_name(ColorBy by);
/// \throw InvalidInput naming `name` and listing the valid names.
ColorBy parse_color_by(const std::string& name);

/// A heat-map range [lo, hi].
struct HeatRange {
  double lo = 0.0, hi = 1.0;
};

/// The default range of a heat map of `values`: distortion [1, p98] (at least 0.01 wide), area
/// 1 ± p98 of |A'/A − 1| (at least ± 0.01), displacement [0, p99] (at least 1e-9 wide); pXX is
/// vfsd::percentile (core/statistics.h: linear interpolation, non-finite values dropped).
HeatRange default_heat_range(Quantity q, const std::vector<double>& values);

struct ColoringSettings {
  ColorBy by = ColorBy::Auto;         ///< Auto: Labels with a scenario, else None
  std::optional<ColorMap> colormap;   ///< default: Diverging for Area, Viridis otherwise
  std::optional<HeatRange> range;     ///< default: default_heat_range of the data
};

/// Sets scene.vertex_colors (and scene.colorbar for a heat map) as `settings` say; None leaves them
/// empty (the surface colour).
/// \throw InvalidInput when Labels has no scenario or a heat map no deformed mesh.
void color_scene(Scene& scene, const SceneInput& input, const ColoringSettings& settings);

}  // namespace vfsd::render
