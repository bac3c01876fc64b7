# Boundary-constraint baselines behind the Deformer interface (docs/baselines.md §1, docs/design.md
# "Code conventions" R15).
# CGAL (GPL-3.0-or-later Surface_mesh_deformation) is linked PRIVATE and compiled only in cgal_arap.cpp.
# Sparse Cholesky is Eigen's SimplicialLLT/LDLT: without OpenBLAS (not installed), CHOLMOD supernodal
# runs on reference BLAS and is not faster at the sizes we test (docs/baselines.md §1(b)).
if(NOT TARGET CGAL::Eigen3_support)
  include(CGAL_Eigen3_support)
endif()

vfsd_library(vfsd_baselines
  SOURCES constraint_split.cpp laplacian_operators.cpp polyharmonic_deformer.cpp lse_deformer.cpp cgal_arap.cpp
          rigid_handle_deformer.cpp kelvinlet.cpp kelvinlet_deformer.cpp
  PUBLIC_DEPS vfsd_deform
  PRIVATE_DEPS CGAL::CGAL CGAL::Eigen3_support)
