#pragma once
/// \file colormap.h
/// Colour maps for per-vertex heat maps (viridis for magnitudes, a blue-white-red diverging map for
/// ratios around 1) and the region palette of the renderer.

#include <array>
#include <string>
#include <vector>

#include "deform/regions.h"

namespace vfsd::render {

/// Linear RGB in [0,1].
struct Rgb {
  float r = 0.f, g = 0.f, b = 0.f;
};

enum class ColorMap { Viridis, Diverging, Heat };

/// "viridis", "diverging", "heat".
const char* colormap_name(ColorMap map);
/// \throw InvalidInput listing the valid names.
ColorMap parse_colormap(const std::string& name);

/// The colour of `t` in [0,1] (clamped; NaN gives mid grey).
Rgb colormap(ColorMap map, double t);

/// Maps values to colours with `t = (v − lo)/(hi − lo)`; hi ≤ lo maps everything to t = 0.5.
std::vector<Rgb> apply_colormap(ColorMap map, const std::vector<double>& values, double lo, double hi);

/// The colour of each region: region_rgb of deform/region_palette.h (the PLY of `vfsd regions` uses it too).
Rgb region_color(Region region);

/// Colours of the overlays.
inline constexpr Rgb kInnerBoundaryColor{0.85f, 0.12f, 0.10f};
inline constexpr Rgb kOuterBoundaryColor{0.10f, 0.25f, 0.85f};
inline constexpr Rgb kKnobColor{0.98f, 0.85f, 0.10f};
inline constexpr Rgb kJointColor{0.97f, 0.97f, 0.97f};
inline constexpr Rgb kSurfaceColor{0.78f, 0.78f, 0.80f};

}  // namespace vfsd::render
