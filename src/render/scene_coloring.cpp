#include "render/scene_coloring.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/errors.h"
#include "core/statistics.h"

namespace vfsd::render {

namespace {

constexpr std::array<ColorBy, 6> kColorBys = {ColorBy::Auto,         ColorBy::Labels, ColorBy::Distortion,
                                              ColorBy::Area,         ColorBy::Displacement, ColorBy::None};

/// The q-quantile of `values` (core/statistics.h: type 7, non-finite dropped); 0 when none is finite,
/// so the range falls back to its minimum width.
double quantile_or_zero(const std::vector<double>& values, double q) { return percentile(values, q).value_or(0.0); }

Quantity quantity_of(ColorBy by) {
  return by == ColorBy::Distortion ? Quantity::Distortion
         : by == ColorBy::Area     ? Quantity::Area
                                   : Quantity::Displacement;
}

/// The colour-bar label of a quantity (the bitmap font has no Greek letters).
const char* bar_label(Quantity q) {
  return q == Quantity::Distortion ? "S1/S2" : q == Quantity::Area ? "A'/A" : "|DX|";
}

void color_by_quantity(Scene& scene, const SceneInput& input, Quantity q, const ColoringSettings& settings) {
  const std::vector<double> values = vertex_quantity(input.rest, input.shown(), q);
  const HeatRange range = settings.range ? *settings.range : default_heat_range(q, values);
  VFSD_CHECK(range.hi > range.lo, "heat-map range: expected lo < hi, got ", range.lo, ",", range.hi);
  const ColorMap map = settings.colormap.value_or(q == Quantity::Area ? ColorMap::Diverging : ColorMap::Viridis);
  scene.vertex_colors = apply_colormap(map, values, range.lo, range.hi);
  scene.colorbar = ColorBar{map, range.lo, range.hi, bar_label(q)};
}

}  // namespace

const char* color_by_name(ColorBy by) {
  switch (by) {
    case ColorBy::Auto: return "auto";
    case ColorBy::Labels: return "labels";
    case ColorBy::Distortion: return "distortion";
    case ColorBy::Area: return "area";
    case ColorBy::Displacement: return "displacement";
    case ColorBy::None: return "none";
  }
  return "?";
}

ColorBy parse_color_by(const std::string& name) {
  for (ColorBy by : kColorBys)
    if (name == color_by_name(by)) return by;
  VFSD_THROW(InvalidInput, "--color '", name, "' (valid: auto, labels, distortion, area, displacement, none)");
}

HeatRange default_heat_range(Quantity q, const std::vector<double>& values) {
  if (q == Quantity::Distortion) {  // 1 = conformal; the 98th percentile, outliers saturate
    const double lo = 1.0;
    return {lo, std::max(quantile_or_zero(values, 0.98), lo + 0.01)};
  }
  if (q == Quantity::Area) {  // symmetric about 1 = preserved
    std::vector<double> dev;
    dev.reserve(values.size());
    for (double v : values) dev.push_back(std::fabs(v - 1.0));
    const double m = std::max(quantile_or_zero(dev, 0.98), 0.01);
    return {1.0 - m, 1.0 + m};
  }
  const double lo = 0.0;
  return {lo, std::max(quantile_or_zero(values, 0.99), lo + 1e-9)};
}

void color_scene(Scene& scene, const SceneInput& input, const ColoringSettings& settings) {
  const ColorBy by = settings.by != ColorBy::Auto ? settings.by : input.scenario ? ColorBy::Labels : ColorBy::None;
  if (by == ColorBy::None) return;
  if (by == ColorBy::Labels) {
    VFSD_CHECK(input.scenario, "--color labels: needs a scenario (regions come from its boundaries)");
    scene.vertex_colors.clear();
    for (Region r : input.scenario->problem->regions.labels) scene.vertex_colors.push_back(region_color(r));
    return;
  }
  VFSD_CHECK(input.deformed, "--color ", color_by_name(by), ": needs --deformed MESH");
  color_by_quantity(scene, input, quantity_of(by), settings);
}

}  // namespace vfsd::render
