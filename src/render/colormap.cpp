#include "render/colormap.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "deform/region_palette.h"

namespace vfsd::render {

namespace {
// Viridis sampled at 9 evenly spaced points (matplotlib's table), interpolated linearly.
constexpr std::array<Rgb, 9> kViridis = {{{0.267f, 0.005f, 0.329f},
                                          {0.283f, 0.141f, 0.458f},
                                          {0.254f, 0.265f, 0.530f},
                                          {0.207f, 0.372f, 0.553f},
                                          {0.164f, 0.471f, 0.558f},
                                          {0.128f, 0.567f, 0.551f},
                                          {0.135f, 0.659f, 0.518f},
                                          {0.267f, 0.749f, 0.441f},
                                          {0.993f, 0.906f, 0.144f}}};
// Blue - white - red (a short version of matplotlib's "coolwarm"/"RdBu_r").
constexpr std::array<Rgb, 5> kDiverging = {{{0.230f, 0.299f, 0.754f},
                                            {0.552f, 0.690f, 0.996f},
                                            {0.950f, 0.950f, 0.950f},
                                            {0.957f, 0.603f, 0.482f},
                                            {0.706f, 0.016f, 0.150f}}};
// Black-body-like: dark red - red - orange - yellow - white.
constexpr std::array<Rgb, 5> kHeat = {{{0.25f, 0.0f, 0.0f},
                                       {0.75f, 0.05f, 0.0f},
                                       {0.98f, 0.45f, 0.02f},
                                       {1.0f, 0.85f, 0.2f},
                                       {1.0f, 1.0f, 0.9f}}};

template <std::size_t N>
Rgb sample(const std::array<Rgb, N>& table, double t) {
  const double x = t * (N - 1);
  const int i = std::clamp(static_cast<int>(std::floor(x)), 0, static_cast<int>(N) - 2);
  const float f = static_cast<float>(x - i);
  const Rgb& a = table[i];
  const Rgb& b = table[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}
}  // namespace


const char* colormap_name(ColorMap map) {
  switch (map) {
    case ColorMap::Viridis: return "viridis";
    case ColorMap::Diverging: return "diverging";
    case ColorMap::Heat: return "heat";
  }
  return "?";
}

ColorMap parse_colormap(const std::string& name) {
  for (ColorMap m : {ColorMap::Viridis, ColorMap::Diverging, ColorMap::Heat})
    if (name == colormap_name(m)) return m;
  VFSD_THROW(InvalidInput, "unknown colour map '", name, "' (valid: viridis, diverging, heat)");
}

Rgb colormap(ColorMap map, double t) {
  if (std::isnan(t)) return {0.5f, 0.5f, 0.5f};
  t = std::clamp(t, 0.0, 1.0);
  switch (map) {
    case ColorMap::Viridis: return sample(kViridis, t);
    case ColorMap::Diverging: return sample(kDiverging, t);
    case ColorMap::Heat: return sample(kHeat, t);
  }
  return {0.5f, 0.5f, 0.5f};
}

std::vector<Rgb> apply_colormap(ColorMap map, const std::vector<double>& values, double lo, double hi) {
  std::vector<Rgb> out;
  out.reserve(values.size());
  for (double v : values) out.push_back(colormap(map, hi > lo ? (v - lo) / (hi - lo) : 0.5));
  return out;
}

Rgb region_color(Region region) {
  const std::array<float, 3> c = region_rgb(region);
  return {c[0], c[1], c[2]};
}

}  // namespace vfsd::render
