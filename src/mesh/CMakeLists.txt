# Mesh data structure, validation and procedural meshes: Eigen (and TBB inside normals_plan.cpp, for the normals).
vfsd_library(vfsd_mesh
  SOURCES mesh.cpp normals_plan.cpp validate.cpp builtin.cpp edge_bisection.cpp ply_properties.cpp
  PUBLIC_DEPS vfsd_core Eigen3::Eigen
  PRIVATE_DEPS TBB::tbb)

# File IO through CGAL: kept in its own target so CGAL headers are compiled in one translation unit.
vfsd_library(vfsd_mesh_io
  SOURCES io.cpp
  PUBLIC_DEPS vfsd_mesh
  PRIVATE_DEPS CGAL::CGAL)
