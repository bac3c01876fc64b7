vfsd_library(vfsd_deform
  SOURCES regions.cpp controls.cpp integrator.cpp preflight.cpp problem.cpp deformer.cpp vfsd_deformer.cpp vfsd_field.cpp reference_error.cpp path_line_batch.cpp
          tube_fatness.cpp
  PUBLIC_DEPS vfsd_field vfsd_mesh TBB::tbb)
