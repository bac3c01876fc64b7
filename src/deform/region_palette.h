#pragma once
/// \file region_palette.h
/// The one colour of each region, shared by every picture of the labels: the renderer's
/// `--color labels` (linear RGB in [0,1]) and the coloured PLY of `vfsd regions` (8-bit). One table, so
/// a figure and a PLY opened in a mesh viewer show the same handle, bands, support and fixed part.
/// Handle orange, inner band red, support green, outer band blue, fixed grey (the boundary tubes
/// reuse the band colours: inner red, outer blue).

#include <array>
#include <cmath>

#include "deform/regions.h"

namespace vfsd {

/// Linear RGB in [0,1] of `region` (an out-of-range value gets the fixed grey).
constexpr std::array<float, 3> region_rgb(Region region) {
  switch (region) {
    case Region::Handle: return {0.96f, 0.70f, 0.25f};
    case Region::InnerBand: return {0.85f, 0.12f, 0.10f};
    case Region::Support: return {0.45f, 0.78f, 0.45f};
    case Region::OuterBand: return {0.10f, 0.25f, 0.85f};
    case Region::Fixed: break;
  }
  return {0.72f, 0.72f, 0.74f};
}

/// region_rgb in 8 bits per channel (rounded to nearest, as a PNG would store it).
inline std::array<unsigned char, 3> region_rgb8(Region region) {
  const std::array<float, 3> c = region_rgb(region);
  std::array<unsigned char, 3> out{};
  for (int i = 0; i < 3; ++i) out[i] = static_cast<unsigned char>(std::lround(255.0f * c[i]));
  return out;
}

}  // namespace vfsd
