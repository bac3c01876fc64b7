# Pure functions of the implicit-boundary field: no mesh, no threads; Eigen only.
vfsd_library(vfsd_field
  SOURCES segment_distance.cpp polygon_distance.cpp blend.cpp rigid_motion.cpp motion_fields.cpp
          vector_field.cpp deformation_field.cpp field_kernel.cpp
  PUBLIC_DEPS vfsd_core Eigen3::Eigen)
