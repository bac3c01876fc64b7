// The renderer: a known scene (unit cube, fixed camera) checked by pixel coverage and colours, the
// colour bar against the colour map, PNG round trip, and failures with a message instead of a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/errors.h"
#include "deform/region_palette.h"
#include "mesh/builtin.h"
#include "render/colormap.h"
#include "render/engine.h"
#include "render/image.h"
#include "render/quantities.h"

namespace vfsd::render {
namespace {

/// A GL engine, or nullptr (the test then skips) when no GL context exists at all on this machine.
std::unique_ptr<Engine> gl_engine_or_null(std::string* why) {
  try {
    return make_engine("auto");
  } catch (const BackendUnavailable& e) {
    *why = e.what();
    return nullptr;
  }
}

Scene cube_scene(Rgb color) {
  Scene s;
  const Mesh cube = make_box(BoxSettings{.size_x = 1, .size_y = 1, .size_z = 1, .nx = 4, .ny = 4, .nz = 4});
  s.V = cube.V.rowwise() - Eigen::RowVector3d(0.5, 0.5, 0.5);  // centred at the origin
  s.F = cube.F;
  s.vertex_colors.assign(s.V.rows(), color);
  s.camera.eye = {0, 0, 4};  // looking straight at the +z face
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 1, 0};
  s.camera.fov_y_deg = 30.0;
  return s;
}

bool is_white(const std::uint8_t* p) { return p[0] > 250 && p[1] > 250 && p[2] > 250; }

TEST(Render, CubeCoverageAndColour) {
  std::string why;
  auto engine = gl_engine_or_null(&why);
  if (!engine) GTEST_SKIP() << "no GL context: " << why;
  const RenderSettings rs{.width = 200, .height = 200, .samples = 8};
  const Image img = engine->render(cube_scene({0.9f, 0.1f, 0.1f}), rs);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 200);
  // The front face z = 0.5 at distance 3.5 spans 2·atan(0.5/3.5) of the 30° field of view; the
  // sides are seen edge-on, so the coverage is that square.
  const double half = 0.5 / 3.5 / std::tan(15.0 * M_PI / 180.0) * 100.0;  // half side in pixels
  const double expected = (2 * half) * (2 * half) / (200.0 * 200.0);
  int covered = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) covered += !is_white(img.at(x, y));
  const double coverage = covered / (200.0 * 200.0);
  EXPECT_NEAR(coverage, expected, 0.03) << "expected a centred square of " << 2 * half << " px";
  // Corners are background, the centre is the (lit) red of the cube.
  for (auto [x, y] : {std::pair{2, 2}, {197, 2}, {2, 197}, {197, 197}}) EXPECT_TRUE(is_white(img.at(x, y)));
  const std::uint8_t* c = img.at(100, 100);
  EXPECT_GT(c[0], 180);
  EXPECT_LT(c[1], 80);
  EXPECT_LT(c[2], 80);
  // The square is centred: symmetric coverage left/right and top/bottom of the centre row/column.
  int left = 0, right = 0, top = 0, bottom = 0;
  for (int i = 0; i < 200; ++i) {
    (i < 100 ? left : right) += !is_white(img.at(i, 100));
    (i < 100 ? top : bottom) += !is_white(img.at(100, i));
  }
  EXPECT_NEAR(left, right, 2);
  EXPECT_NEAR(top, bottom, 2);
}

TEST(Render, OverlaysAndCameraFit) {
  std::string why;
  auto engine = gl_engine_or_null(&why);
  if (!engine) GTEST_SKIP() << "no GL context: " << why;
  Scene s;  // overlays only: a blue square tube and a yellow stick, camera fitted
  s.tubes.push_back(Tube{{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, true, 0.08, kOuterBoundaryColor});
  Positions pts(4, 3);
  pts << -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0;
  const auto [c, r] = bounding_sphere(pts);
  EXPECT_NEAR(r, std::sqrt(2.0), 1e-9);
  s.camera = fit_camera(c, r, CameraFit{.view = {0, 0, -1}, .up = {0, 1, 0}}, 1.0);
  const Image img = engine->render(s, RenderSettings{.width = 160, .height = 160});
  // The tube's left edge crosses the centre row; its colour is blue; the centre is empty.
  EXPECT_TRUE(is_white(img.at(80, 80)));
  int blue = 0;
  for (int x = 0; x < 160; ++x) {
    const std::uint8_t* p = img.at(x, 80);
    blue += p[2] > 120 && p[0] < 100;
  }
  EXPECT_GE(blue, 4);
}

TEST(Render, HeatMapColourBarMatchesValues) {
  std::string why;
  auto engine = gl_engine_or_null(&why);
  Scene s = cube_scene({0.5f, 0.5f, 0.5f});
  const double lo = 1.0, hi = 3.0;
  std::vector<double> values(s.V.rows());
  for (Eigen::Index v = 0; v < s.V.rows(); ++v) values[v] = lo + (hi - lo) * (s.V(v, 1) + 0.5);
  s.vertex_colors = apply_colormap(ColorMap::Viridis, values, lo, hi);
  s.colorbar = ColorBar{ColorMap::Viridis, lo, hi, "S1/S2"};
  Image img;
  if (engine) {
    img = engine->render(s, RenderSettings{.width = 400, .height = 300});
  } else {  // the bar is 2-D drawing: check it without GL too
    img = Image(400, 300);
    draw_decorations(img, s);
  }
  const ColorBarLayout l = colorbar_layout(400, 300);
  ASSERT_LT(l.x0, l.x1);
  ASSERT_LT(l.y0, l.y1);
  EXPECT_NEAR(colorbar_value(l, l.y0, lo, hi), hi, 1e-12);
  EXPECT_NEAR(colorbar_value(l, l.y1 - 1, lo, hi), lo, 1e-12);
  for (int y = l.y0; y < l.y1; y += 7) {
    const double v = colorbar_value(l, y, lo, hi);
    const Rgb want = colormap(ColorMap::Viridis, (v - lo) / (hi - lo));
    const Rgb got = img.get((l.x0 + l.x1) / 2, y);
    EXPECT_NEAR(got.r, want.r, 2.5 / 255) << "row " << y;
    EXPECT_NEAR(got.g, want.g, 2.5 / 255) << "row " << y;
    EXPECT_NEAR(got.b, want.b, 2.5 / 255) << "row " << y;
  }
  // Tick labels are drawn (dark ink right of the bar at the top and bottom ticks).
  auto ink_near = [&](int y) {
    int n = 0;
    for (int yy = y - 8; yy <= y + 8; ++yy)
      for (int x = l.x1 + 6; x < std::min(img.width, l.x1 + 50); ++x)
        if (yy >= 0 && yy < img.height && img.at(x, yy)[0] < 60) ++n;
    return n;
  };
  EXPECT_GT(ink_near(l.y0), 5);
  EXPECT_GT(ink_near(l.y1 - 1), 5);
  if (engine) {  // and the mesh shows the low (purple) and high (yellow) ends on the front face
    const std::uint8_t* top = img.at(200, 150 - 45);
    const std::uint8_t* bottom = img.at(200, 150 + 45);
    EXPECT_GT(top[1], bottom[1]);  // viridis brightens towards the top (high values)
  }
}

// One palette: the renderer's region colours are region_rgb, and a pixel drawn in one stores the
// bytes region_rgb8 gives the PLY of `vfsd regions`.
TEST(Render, RegionColoursAreTheSharedPalette) {
  for (Region r : {Region::Handle, Region::InnerBand, Region::Support, Region::OuterBand, Region::Fixed}) {
    const Rgb c = region_color(r);
    const auto want = region_rgb(r);
    EXPECT_EQ(c.r, want[0]);
    EXPECT_EQ(c.g, want[1]);
    EXPECT_EQ(c.b, want[2]);
    Image px(1, 1);
    px.set(0, 0, c);
    const auto bytes = region_rgb8(r);
    EXPECT_EQ(std::vector<std::uint8_t>(px.rgb.begin(), px.rgb.end()),
              std::vector<std::uint8_t>(bytes.begin(), bytes.end()))
        << region_name(r);
  }
  EXPECT_EQ(region_rgb8(Region::Handle), (std::array<unsigned char, 3>{245, 179, 64}));  // orange
}

TEST(Render, ColorMapEnds) {
  const Rgb a = colormap(ColorMap::Viridis, 0.0), b = colormap(ColorMap::Viridis, 1.0);
  EXPECT_NEAR(a.r, 0.267, 1e-3);
  EXPECT_NEAR(b.g, 0.906, 1e-3);
  const Rgb mid = colormap(ColorMap::Diverging, 0.5);
  EXPECT_GT(mid.r, 0.9);
  EXPECT_GT(mid.b, 0.9);
  EXPECT_THROW(parse_colormap("jet"), InvalidInput);
}

TEST(Render, QuantitiesOfKnownMaps) {
  const Mesh m = make_box(BoxSettings{.size_x = 1, .size_y = 1, .size_z = 1, .nx = 2, .ny = 2, .nz = 2});
  Positions X = m.V;
  X.col(0) *= 2.0;  // stretch x by 2: side faces' σ1/σ2 = 2, their area doubles
  const auto disp = vertex_quantity(m, X, Quantity::Displacement);
  for (int v = 0; v < m.num_vertices(); ++v) EXPECT_NEAR(disp[v], m.V(v, 0), 1e-12);
  const auto conf = vertex_quantity(m, m.V, Quantity::Distortion);
  for (double c : conf) EXPECT_NEAR(c, 1.0, 1e-9);
  const auto area = vertex_quantity(m, X, Quantity::Area);
  for (double a : area) {
    EXPECT_GE(a, 1.0 - 1e-9);
    EXPECT_LE(a, 2.0 + 1e-9);
  }
}

TEST(Render, PngRoundTripIsAtomic) {
  const auto dir = std::filesystem::temp_directory_path() / "vfsd_render_test";
  std::filesystem::create_directories(dir);
  Image img(31, 17);
  fill_rect(img, 3, 4, 10, 12, Rgb{1.f, 0.f, 0.f});
  draw_text(img, 12, 2, "1.5E-3", Rgb{0, 0, 0});
  write_png(dir / "a.png", img);
  const Image back = read_png(dir / "a.png");
  EXPECT_EQ(back.width, 31);
  EXPECT_EQ(back.height, 17);
  EXPECT_EQ(back.rgb, img.rgb);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", img), IoError);
}

TEST(Render, NullEngineFailsWithMessage) {
  auto engine = make_engine("null");
  EXPECT_EQ(engine->name(), "null");
  try {
    engine->render(cube_scene({1, 0, 0}), RenderSettings{});
    FAIL() << "the null engine rendered";
  } catch (const BackendUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find("null"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no GL context"), std::string::npos) << e.what();
  }
}

TEST(Render, UnknownEngineListsValidNames) {
  try {
    make_engine("vulkan");
    FAIL();
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vulkan"), std::string::npos) << m;
    EXPECT_NE(m.find("null"), std::string::npos) << m;
  }
}

TEST(Render, InvalidGlContextNameFailsWithMessage) {
  // VFSD_GL names the context provider for "auto"; a bogus one is a clear error, not a crash.
  const char* old = std::getenv("VFSD_GL");
  const std::string saved = old ? old : "";
  setenv("VFSD_GL", "bogus-context", 1);
  try {
    make_engine("auto");
    ADD_FAILURE() << "an engine was created on a bogus context";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bogus-context"), std::string::npos) << e.what();
  }
  if (old)
    setenv("VFSD_GL", saved.c_str(), 1);
  else
    unsetenv("VFSD_GL");
}

}  // namespace
}  // namespace vfsd::render
