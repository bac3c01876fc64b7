#pragma once
/// \file engine.h
/// Render engines behind one interface (STYLE R13): "gl" (OpenGL 4.5 core on the shared headless
/// context provider, src/gpu/gl_context.h: "osmesa", "egl", or "auto"), and "null" (no GL, for CI:
/// it refuses to render with a clear message). Engines are objects passed in, never globals.

#include <memory>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/scene.h"

namespace vfsd::render {

class Engine {
 public:
  virtual ~Engine() = default;
  /// "gl" or "null".
  virtual std::string name() const = 0;
  /// One line about the device, e.g. "gl osmesa: llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
  virtual std::string description() const = 0;
  /// Renders `scene` (3-D part, then title, caption and colour bar on top).
  /// \throw BackendUnavailable when the engine cannot render (the null engine always).
  virtual Image render(const Scene& scene, const RenderSettings& settings) = 0;
};

/// Always throws BackendUnavailable from render().
class NullEngine final : public Engine {
 public:
  std::string name() const override { return "null"; }
  std::string description() const override { return "null (no GL; renders nothing)"; }
  Image render(const Scene& scene, const RenderSettings& settings) override;
};

/// The engine names of this build: "gl", "osmesa", "egl" where compiled in (GL on that context
/// provider), "auto" (GL on the first provider that works; env VFSD_GL decides as for the GLSL
/// backend) and "null".
std::vector<std::string> engine_names();

/// Creates an engine by name. GL engines create their context here.
/// \throw InvalidInput for an unknown name, listing the valid ones;
///        BackendUnavailable when no GL context can be created (the message says why).
std::unique_ptr<Engine> make_engine(const std::string& name);

/// Draws the title, caption and colour bar of `scene` onto `image` (shared by every engine).
void draw_decorations(Image& image, const Scene& scene);

}  // namespace vfsd::render
