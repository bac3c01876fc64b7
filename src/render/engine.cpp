#include "render/engine.h"

#include <algorithm>

#include "core/errors.h"

namespace vfsd::render {

std::unique_ptr<Engine> make_gl_engine(const std::string& context_name);  // gl_engine.cpp
std::vector<std::string> gl_engine_context_names();                         // gl_engine.cpp

Image NullEngine::render(const Scene&, const RenderSettings&) {
  VFSD_THROW(BackendUnavailable,
             "render engine 'null' cannot render: it has no GL context (choose one of: ", [] {
               std::string s;
               for (const auto& n : engine_names())
                 if (n != "null") s += (s.empty() ? "" : ", ") + n;
               return s.empty() ? std::string("none in this build") : s;
             }(), ")");
}

std::vector<std::string> engine_names() {
  std::vector<std::string> names;
  const auto contexts = gl_engine_context_names();
  if (!contexts.empty()) {
    names.push_back("auto");
    names.push_back("gl");
    for (const auto& c : contexts) names.push_back(c);
  }
  names.push_back("null");
  return names;
}

std::unique_ptr<Engine> make_engine(const std::string& name) {
  if (name == "null") return std::make_unique<NullEngine>();
  const auto names = engine_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) {
    return make_gl_engine(name == "gl" ? "auto" : name);
  }
  std::string valid;
  for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
  VFSD_THROW(InvalidInput, "unknown render engine '", name, "' (valid: ", valid, ")");
}

void draw_decorations(Image& image, const Scene& scene) {
  const Rgb ink{0.08f, 0.08f, 0.08f};
  const int scale = image.height >= 380 ? 2 : 1;
  if (!scene.title.empty()) draw_text(image, 10, 10, scene.title, ink, scale);
  if (!scene.caption.empty()) {
    const int w = text_width(scene.caption, scale);
    draw_text(image, std::max(4, (image.width - w) / 2), image.height - 10 * scale - 6, scene.caption, ink, scale);
  }
  if (scene.colorbar) draw_colorbar(image, scene.colorbar->map, scene.colorbar->lo, scene.colorbar->hi, scene.colorbar->label);
}

}  // namespace vfsd::render
