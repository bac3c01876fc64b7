# Pure functions of the implicit-boundary field: no mesh, no threads; Eigen only.
vfsd_library(vfsd_field
  SOURCES segment_distance.cpp polygon_distance.cpp blend.cpp rigid_motion.cpp motion_fields.cpp
          blended_velocity.cpp deformation_field.cpp central_field.cpp field_kernel.cpp segment_lanes_avx512.cpp
          segment_lanes_simd.cpp simd_target.cpp
  PUBLIC_DEPS vfsd_core Eigen3::Eigen
  PRIVATE_DEPS hwy::hwy)
# The kernel's lane loops vectorise only when sqrt need not set errno and comparisons may be
# if-converted (the project reads neither errno nor FP exception flags); `omp simd` marks the lane loops
# (no OpenMP runtime is involved).
set_source_files_properties(field_kernel.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
# Highway compiles segment_lanes_simd.cpp once per SIMD target (issue 21); the same flags let its
# double finish loop vectorise.
set_source_files_properties(segment_lanes_simd.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# Under the sanitizers the per-target copies are slow to compile (on the loaded 2-core VM at -O3: AVX2 +
# scalar 145 s, the baseline target alone 21 s, field_kernel.cpp 32 s): the sanitizer build compiles the
# baseline target only (Highway's scalar fallback on x86-64) and tests it with the hand-written AVX-512
# loops. Every target was run under ASan + UBSan by hand when this was written (issue 21).
if(VFSD_SANITIZE)
  set_property(SOURCE segment_lanes_simd.cpp APPEND PROPERTY COMPILE_DEFINITIONS HWY_COMPILE_ONLY_STATIC)
endif()
