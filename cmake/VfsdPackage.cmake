# The installed CMake package (README "Using the testbed as a library"): `cmake --install build --prefix P`
# installs the module headers (include/<module>/*.h), the static libraries, the `vfsd` tool and
# lib/cmake/vfsd/{vfsdConfig,vfsdConfigVersion,vfsdTargets}.cmake. A downstream project does
#   find_package(vfsd REQUIRED)   target_link_libraries(app PRIVATE vfsd::deform)   (or vfsd::vfsd: all)
# Exported names drop the vfsd_ prefix of the build targets (vfsd_deform -> vfsd::deform); the same
# names exist as ALIAS targets in this build, so a project that add_subdirectory()s the testbed links the
# same targets. The exported targets carry only install-relative paths ($<INSTALL_INTERFACE:include>).
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(vfsd_package_libraries GLOBAL PROPERTY VFSD_LIBRARIES)

# The umbrella: every library of this build.
add_library(vfsd_all INTERFACE)
target_link_libraries(vfsd_all INTERFACE ${vfsd_package_libraries})
set_target_properties(vfsd_all PROPERTIES EXPORT_NAME vfsd)
add_library(vfsd::vfsd ALIAS vfsd_all)

set(vfsd_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/vfsd)
install(TARGETS ${vfsd_package_libraries} vfsd_all EXPORT vfsdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET vfsd)
  install(TARGETS vfsd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# Headers keep their module folder ("deform/problem.h"); the tool's own headers (apps/) need CLI11 and
# stay out.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h"
        PATTERN "apps" EXCLUDE PATTERN "shaders" EXCLUDE)
install(EXPORT vfsdTargets NAMESPACE vfsd:: DESTINATION ${vfsd_package_dir} FILE vfsdTargets.cmake)

# What the config file must find again: the public dependencies and the private ones of the static
# libraries (they appear as $<LINK_ONLY:...> in the exported link interface).
set(VFSD_PACKAGE_HAS_OPENVDB OFF)
if(TARGET OpenVDB::openvdb)
  set(VFSD_PACKAGE_HAS_OPENVDB ON)
endif()
set(VFSD_PACKAGE_HAS_PNG OFF)
if(TARGET vfsd_render)
  set(VFSD_PACKAGE_HAS_PNG ON)
endif()
set(VFSD_PACKAGE_PKG_MODULES "")
if(TARGET vfsd_gpu)
  if(OSMESA_FOUND)
    list(APPEND VFSD_PACKAGE_PKG_MODULES OSMESA osmesa)
  endif()
  if(EGL_FOUND)
    list(APPEND VFSD_PACKAGE_PKG_MODULES EGL egl)
  endif()
endif()
string(REPLACE "vfsd_" "" VFSD_PACKAGE_COMPONENTS "${vfsd_package_libraries}")

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/vfsdConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/package/vfsdConfig.cmake
                              INSTALL_DESTINATION ${vfsd_package_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/vfsdConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/vfsdConfig.cmake ${PROJECT_BINARY_DIR}/package/vfsdConfigVersion.cmake
        DESTINATION ${vfsd_package_dir})
