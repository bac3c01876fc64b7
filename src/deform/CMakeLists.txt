vfsd_library(vfsd_deform
  SOURCES regions.cpp controls.cpp integrator.cpp preflight.cpp problem.cpp deformer.cpp vfsd_deformer.cpp
          vfsd_front.cpp central_boundary.cpp problem_field.cpp reference_error.cpp lane_driver.cpp tube_fatness.cpp
          flow_gradient.cpp jacobian_normals.cpp refinement.cpp refined_vfsd_deformer.cpp
  PUBLIC_DEPS vfsd_field vfsd_mesh TBB::tbb)
# The lane driver's loops vectorise under the same conditions as the field kernel's (src/field).
set_source_files_properties(lane_driver.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
