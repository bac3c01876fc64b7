# The offscreen renderer (issue 7): render::Engine with a GL engine (OpenGL 4.5 core on the shared
# headless context of src/gpu: OSMesa or EGL) and a null engine for CI; PNG output through libpng;
# building scenes (colours, overlays, camera) from a mesh and its scenario.
if(NOT VFSD_WITH_GL OR NOT TARGET vfsd_gpu)
  return()
endif()
find_package(PNG)
if(NOT PNG_FOUND)
  message(STATUS "vfsd: libpng not found; the renderer (vfsd render) is disabled")
  return()
endif()

set(render_private_deps PNG::PNG)

vfsd_library(vfsd_render
  SOURCES colormap.cpp image.cpp scene.cpp quantities.cpp engine.cpp gl_engine.cpp
          scene_coloring.cpp scene_overlays.cpp scene_framing.cpp scene_builder.cpp
  PUBLIC_DEPS vfsd_mesh vfsd_deform
  PRIVATE_DEPS vfsd_gpu ${render_private_deps})
