if(NOT TARGET vfsd_render)
  return()
endif()
vfsd_test(vfsd_render_test
  SOURCES render_test.cpp scene_builder_test.cpp
  DEPS vfsd_render vfsd_mesh vfsd_problem
  LABELS render)
