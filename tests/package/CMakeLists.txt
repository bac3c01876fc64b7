# The installed CMake package (cmake/VfsdPackage.cmake): install into a fresh prefix under this build
# folder, check that the package files are relocatable, then configure examples/ as a separate project
# against that prefix (find_package(vfsd)), build it and run both programs (examples/CMakeLists.txt).
# Needs the whole build (cmake --install installs every library and the tool), so the sanitizer subset
# of scripts/test.sh leaves these out.
if(NOT VFSD_INSTALL)
  return()
endif()
set(vfsd_test_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME package_install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DPREFIX=${vfsd_test_prefix} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP vfsd_installed LABELS package)

# A compiler launcher given to this build (e.g. a compiler cache) is passed on; none is added.
set(vfsd_examples_options -DCMAKE_PREFIX_PATH=${vfsd_test_prefix} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND vfsd_examples_options -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
add_test(NAME package_examples
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/examples
                 ${CMAKE_CURRENT_BINARY_DIR}/examples --build-generator ${CMAKE_GENERATOR}
                 --build-options ${vfsd_examples_options}
                 --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
set_tests_properties(package_examples PROPERTIES FIXTURES_REQUIRED vfsd_installed LABELS package
                     ENVIRONMENT CMAKE_BUILD_PARALLEL_LEVEL=2 TIMEOUT 600)
