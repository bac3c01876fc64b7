#pragma once
/// \file image.h
/// An 8-bit RGB image, atomic PNG output (libpng), and 2-D drawing used on top of the rendered
/// scene: filled rectangles, text in a built-in 5×7 bitmap font, and the heat-map colour bar.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "render/colormap.h"

namespace vfsd::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, top row first, 3 bytes per pixel

  Image() = default;
  Image(int w, int h, std::uint8_t fill = 255) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, fill) {}
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  void set(int x, int y, Rgb c);
  Rgb get(int x, int y) const;
};

/// Writes `image` as an 8-bit RGB PNG, atomically. \throw IoError on failure.
void write_png(const std::filesystem::path& path, const Image& image);
/// Reads an 8-bit RGB or RGBA PNG (alpha dropped). \throw IoError / InvalidInput.
Image read_png(const std::filesystem::path& path);

void fill_rect(Image& image, int x0, int y0, int x1, int y1, Rgb color);  ///< [x0,x1)×[y0,y1), clipped
void draw_rect_outline(Image& image, int x0, int y0, int x1, int y1, Rgb color);

/// Text in the built-in 5×7 font (digits, A–Z, a–z shown as capitals, and " .,:;-+=%()/_<>|'*#").
/// Each glyph cell is 6×8 pixels times `scale`. Unknown characters draw as a box.
void draw_text(Image& image, int x, int y, const std::string& text, Rgb color, int scale = 1);
/// Width in pixels of `text` at `scale`.
int text_width(const std::string& text, int scale = 1);

/// Where the colour bar goes in a width×height image (pixels; the bar spans [x0,x1)×[y0,y1), the
/// top row showing `hi`, the bottom row `lo`).
struct ColorBarLayout {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
ColorBarLayout colorbar_layout(int width, int height);

/// The value shown by bar row y (linear between lo at y1−1 and hi at y0).
double colorbar_value(const ColorBarLayout& layout, int y, double lo, double hi);

/// Draws a vertical colour bar with a frame, min/mid/max tick labels and a label above it.
void draw_colorbar(Image& image, ColorMap map, double lo, double hi, const std::string& label);

/// Formats a tick value compactly ("0.25", "1.3e-05", "-12").
std::string format_tick(double v);

}  // namespace vfsd::render
