vfsd_test(vfsd_field_test
  SOURCES segment_distance_test.cpp polygon_distance_test.cpp blend_test.cpp rigid_motion_test.cpp
          motion_fields_test.cpp blended_velocity_test.cpp deformation_field_test.cpp field_kernel_test.cpp
  DEPS vfsd_field)
