#include "render/scene_builder.h"

#include "core/errors.h"

namespace vfsd::render {

namespace {

void check_input(const SceneInput& input) {
  const int n = input.rest.num_vertices();
  VFSD_CHECK(!input.deformed || input.deformed->rows() == n, "deformed mesh: ", input.deformed->rows(),
             " vertices, the rest mesh has ", n);
  VFSD_CHECK(!input.scenario || input.scenario->problem, "scene input: a scenario without its problem");
  VFSD_CHECK(!input.scenario || input.scenario->problem->regions.labels.size() == static_cast<std::size_t>(n),
             "scene input: the scenario labels ", input.scenario->problem->regions.labels.size(),
             " vertices, the rest mesh has ", n);
}

}  // namespace

Scene build_scene(const SceneInput& input, const SceneSettings& settings) {
  check_input(input);
  Scene scene;
  scene.V = input.shown();
  scene.F = input.rest.F;
  scene.title = settings.title;
  scene.caption = settings.caption;
  color_scene(scene, input, settings.coloring);
  add_overlays(scene, input, settings.overlays);
  scene.camera = frame_camera(scene, input, settings.framing);
  return scene;
}

}  // namespace vfsd::render
