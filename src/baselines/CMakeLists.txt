# Boundary-constraint baselines behind the Deformer interface (docs/baselines.md §1, docs/design.md
# "Code conventions" R15).
# CGAL (GPL-3.0-or-later Surface_mesh_deformation) is linked PRIVATE and compiled only in cgal_arap.cpp.
# Sparse Cholesky (sparse_cholesky.cpp, the only TU with CHOLMOD's headers): CHOLMOD supernodal from
# libsuitesparse-dev on the system BLAS (OpenBLAS, libopenblas0-pthread, from scripts/setup.sh), Eigen's
# simplicial factorisations when CHOLMOD is missing (docs/baselines.md §1(b)). Debian 12 ships no
# pkg-config file for CHOLMOD, so it is found by header and library.
find_path(VFSD_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(VFSD_CHOLMOD_LIBRARY cholmod)
if(NOT TARGET CGAL::Eigen3_support)
  include(CGAL_Eigen3_support)
endif()

vfsd_library(vfsd_baselines
  SOURCES constraint_split.cpp laplacian_operators.cpp polyharmonic_deformer.cpp lse_deformer.cpp cgal_arap.cpp
          rigid_handle_deformer.cpp kelvinlet.cpp kelvinlet_deformer.cpp sparse_cholesky.cpp
  PUBLIC_DEPS vfsd_deform
  PRIVATE_DEPS CGAL::CGAL CGAL::Eigen3_support)
if(VFSD_CHOLMOD_INCLUDE_DIR AND VFSD_CHOLMOD_LIBRARY)
  target_include_directories(vfsd_baselines PRIVATE ${VFSD_CHOLMOD_INCLUDE_DIR})
  target_link_libraries(vfsd_baselines PRIVATE ${VFSD_CHOLMOD_LIBRARY})
  set_source_files_properties(sparse_cholesky.cpp PROPERTIES COMPILE_DEFINITIONS VFSD_HAVE_CHOLMOD)
  message(STATUS "vfsd_baselines: CHOLMOD ${VFSD_CHOLMOD_LIBRARY}")
else()
  message(STATUS "vfsd_baselines: CHOLMOD not found, Eigen's simplicial Cholesky only")
endif()
