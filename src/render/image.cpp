#include "render/image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace vfsd::render {

namespace {
std::uint8_t to_byte(float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.f, 1.f) * 255.f)); }

// 5×7 glyphs, one string of 7 rows of 5 columns ('#' = ink).
const std::map<char, const char*>& glyphs() {
  static const std::map<char, const char*> g = {
      {'0', " ### #   ##  ### # ###  ##   # ### "},
      {'1', "  #   ##    #    #    #    #   ### "},
      {'2', " ### #   #    #   #   #   #   #####"},
      {'3', "#####   #   #     #     ##   # ### "},
      {'4', "   #   ##  # # #  # #####   #    # "},
      {'5', "######    ####     #    ##   # ### "},
      {'6', "  ##  #   #    #### #   ##   # ### "},
      {'7', "#####    #   #   #   #    #    #   "},
      {'8', " ### #   ##   # ### #   ##   # ### "},
      {'9', " ### #   ##   # ####    #   #  ##  "},
      {'A', " ### #   ##   #######   ##   ##   #"},
      {'B', "#### #   ##   ##### #   ##   ##### "},
      {'C', " ### #   ##    #    #    #   # ### "},
      {'D', "###  #  # #   ##   ##   ##  # ###  "},
      {'E', "######    #    #### #    #    #####"},
      {'F', "######    #    #### #    #    #    "},
      {'G', " ### #   ##    # ####   ##   # ####"},
      {'H', "#   ##   ##   #######   ##   ##   #"},
      {'I', " ###   #    #    #    #    #   ### "},
      {'J', "  ###   #    #    #    # #  #  ##  "},
      {'K', "#   ##  # # #  ##   # #  #  # #   #"},
      {'L', "#    #    #    #    #    #    #####"},
      {'M', "#   ### ### # ##   ##   ##   ##   #"},
      {'N', "#   ##   ###  ## # ##  ###   ##   #"},
      {'O', " ### #   ##   ##   ##   ##   # ### "},
      {'P', "#### #   ##   ##### #    #    #    "},
      {'Q', " ### #   ##   ##   ## # ##  #  ## #"},
      {'R', "#### #   ##   ##### # #  #  # #   #"},
      {'S', " #####    #     ###     #    ##### "},
      {'T', "#####  #    #    #    #    #    #  "},
      {'U', "#   ##   ##   ##   ##   ##   # ### "},
      {'V', "#   ##   ##   ##   ##   # # #   #  "},
      {'W', "#   ##   ##   ## # ## # ## # # # # "},
      {'X', "#   ##   # # #   #   # # #   ##   #"},
      {'Y', "#   ##   # # #   #    #    #    #  "},
      {'Z', "#####    #   #   #   #   #    #####"},
      {' ', "                                   "},
      {'.', "                          ##   ##  "},
      {',', "                     ##   ##   #   "},
      {':', "      ##   ##        ##   ##       "},
      {';', "      ##   ##        ##   ##   #   "},
      {'-', "                ###                "},
      {'+', "       #    #  #####  #    #       "},
      {'=', "          #####     #####          "},
      {'%', "##   ##  #   #   #   #   #  ##   ##"},
      {'(', "   #   #   #    #    #     #     # "},
      {')', " #     #     #    #    #   #   #   "},
      {'/', "         #   #   #   #   #         "},
      {'_', "                              #####"},
      {'<', "   #   #   #   #     #     #     # "},
      {'>', " #     #     #     #   #   #   #   "},
      {'|', "  #    #    #    #    #    #    #  "},
      {'\'', "  #    #   #                       "},
      {'*', "       #  # # # ### # # #  #       "},
      {'#', " # #  # # ##### # # ##### # #  # # "},
      {'?', " ### #   #    #   #   #         #  "},
      {'[', " ###  #    #    #    #    #    ### "},
      {']', " ###    #    #    #    #    #  ### "},
      {'~', "           #  ## ##                "},
  };
  return g;
}
}  // namespace

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  std::uint8_t* p = at(x, y);
  p[0] = to_byte(c.r);
  p[1] = to_byte(c.g);
  p[2] = to_byte(c.b);
}

Rgb Image::get(int x, int y) const {
  const std::uint8_t* p = at(x, y);
  return {p[0] / 255.f, p[1] / 255.f, p[2] / 255.f};
}

void write_png(const std::filesystem::path& path, const Image& image) {
  VFSD_CHECK(image.width > 0 && image.height > 0, path.string(), ": cannot write an empty image");
  const std::filesystem::path tmp = temporary_path_for(path);
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) VFSD_THROW(IoError, path.string(), ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    VFSD_THROW(IoError, path.string(), ": libpng failed to write the image");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(image.at(0, y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool ok = std::fflush(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    VFSD_THROW(IoError, path.string(), ": write failed (disk full?)");
  }
  commit_temporary(tmp, path);
}

Image read_png(const std::filesystem::path& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    VFSD_THROW(IoError, path.string(), ": cannot read PNG (", img.message, ")");
  img.format = PNG_FORMAT_RGB;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr)) {
    png_image_free(&img);
    VFSD_THROW(InvalidInput, path.string(), ": bad PNG (", img.message, ")");
  }
  return out;
}

void fill_rect(Image& image, int x0, int y0, int x1, int y1, Rgb color) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) image.set(x, y, color);
}

void draw_rect_outline(Image& image, int x0, int y0, int x1, int y1, Rgb color) {
  fill_rect(image, x0, y0, x1, y0 + 1, color);
  fill_rect(image, x0, y1 - 1, x1, y1, color);
  fill_rect(image, x0, y0, x0 + 1, y1, color);
  fill_rect(image, x1 - 1, y0, x1, y1, color);
}

int text_width(const std::string& text, int scale) { return static_cast<int>(text.size()) * 6 * scale; }

void draw_text(Image& image, int x, int y, const std::string& text, Rgb color, int scale) {
  const auto& g = glyphs();
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    auto it = g.find(c);
    const int gx = x + static_cast<int>(i) * 6 * scale;
    if (it == g.end()) {
      draw_rect_outline(image, gx, y, gx + 5 * scale, y + 7 * scale, color);
      continue;
    }
    const char* rows = it->second;
    for (int r = 0; r < 7; ++r)
      for (int col = 0; col < 5; ++col)
        if (rows[r * 5 + col] == '#') fill_rect(image, gx + col * scale, y + r * scale, gx + (col + 1) * scale, y + (r + 1) * scale, color);
  }
}

ColorBarLayout colorbar_layout(int width, int height) {
  ColorBarLayout l;
  const int bar_w = std::max(8, width / 40);
  l.x1 = width - std::max(64, width / 8);
  l.x0 = l.x1 - bar_w;
  l.y0 = height / 5;
  l.y1 = height - height / 5;
  return l;
}

double colorbar_value(const ColorBarLayout& l, int y, double lo, double hi) {
  const int rows = l.y1 - l.y0;
  if (rows <= 1) return lo;
  const double t = static_cast<double>(l.y1 - 1 - y) / (rows - 1);
  return lo + t * (hi - lo);
}

std::string format_tick(double v) {
  char buf[32];
  const double a = std::fabs(v);
  if (v == 0.0)
    std::snprintf(buf, sizeof buf, "0");
  else if (a >= 1e4 || a < 1e-3)
    std::snprintf(buf, sizeof buf, "%.2e", v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void draw_colorbar(Image& image, ColorMap map, double lo, double hi, const std::string& label) {
  const ColorBarLayout l = colorbar_layout(image.width, image.height);
  for (int y = l.y0; y < l.y1; ++y) {
    const double v = colorbar_value(l, y, lo, hi);
    const Rgb c = colormap(map, hi > lo ? (v - lo) / (hi - lo) : 0.5);
    fill_rect(image, l.x0, y, l.x1, y + 1, c);
  }
  const Rgb ink{0.1f, 0.1f, 0.1f};
  draw_rect_outline(image, l.x0 - 1, l.y0 - 1, l.x1 + 1, l.y1 + 1, ink);
  const int scale = image.height >= 500 ? 2 : 1;
  const auto tick = [&](int y, double v) {
    fill_rect(image, l.x1 + 1, y, l.x1 + 5, y + 1, ink);
    draw_text(image, l.x1 + 7, y - 3 * scale, format_tick(v), ink, scale);
  };
  tick(l.y0, hi);
  tick((l.y0 + l.y1 - 1) / 2, 0.5 * (lo + hi));
  tick(l.y1 - 1, lo);
  if (!label.empty()) {
    const int w = text_width(label, scale);
    const int x = std::max(2, std::min(l.x0 + (l.x1 - l.x0) / 2 - w / 2, image.width - w - 2));
    draw_text(image, x, l.y0 - 14 * scale, label, ink, scale);
  }
}

}  // namespace vfsd::render
