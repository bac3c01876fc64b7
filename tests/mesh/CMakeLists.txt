vfsd_test(vfsd_mesh_test
  SOURCES mesh_test.cpp normals_plan_test.cpp io_test.cpp validate_test.cpp builtin_test.cpp edge_bisection_test.cpp
  DEPS vfsd_mesh_io)
