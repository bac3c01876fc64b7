# Finds the Debian packages the testbed builds against (installed by scripts/setup.sh).
include_guard(GLOBAL)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Google Highway: the field kernel's segment loop and the FMA-peak benchmark, one source for every SIMD
# target with run-time dispatch (src/field/segment_lanes_simd.h, issue 21).
find_package(hwy REQUIRED)

# CGAL: header-only here; keep it in few translation units (see docs/design.md).
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)

# OpenVDB ships a Find module (not a config package) that needs Boost.Iostreams.
# (cmake/vfsdConfig.cmake.in looks in the same folder for the installed package's users.)
set(VFSD_OPENVDB_MODULE_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
list(APPEND CMAKE_MODULE_PATH ${VFSD_OPENVDB_MODULE_DIR})
find_package(OpenVDB QUIET)

find_package(PkgConfig REQUIRED)
if(VFSD_WITH_GL)
  if(VFSD_GL_OSMESA)
    pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  else()
    set(OSMESA_FOUND FALSE)  # a build folder configured with it before keeps pkg-config's cached result
  endif()
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  if(NOT OSMESA_FOUND AND NOT EGL_FOUND)
    message(STATUS "vfsd: neither OSMesa nor EGL found; GL backend disabled")
    set(VFSD_WITH_GL OFF)
  endif()
endif()

if(VFSD_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(VFSD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
