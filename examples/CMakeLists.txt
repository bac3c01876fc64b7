# Two programs that use the testbed as a library through its installed CMake package (README "Using the
# testbed as a library"):
#   cmake --install build --prefix /opt/vfsd
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/vfsd && cmake --build build-examples
# CI configures and builds this folder against a fresh install (tests/package/CMakeLists.txt) and runs
# both programs (ctest here).
cmake_minimum_required(VERSION 3.20)
project(vfsd_examples LANGUAGES C CXX)

find_package(vfsd 0.1 REQUIRED)

add_executable(deform_two_polygons deform_two_polygons.cpp)
target_link_libraries(deform_two_polygons PRIVATE vfsd::vfsd)

add_executable(compare_thin_plate compare_thin_plate.cpp)
# One module is enough when that is all a program needs; the methods' registry pulls in the baselines.
target_link_libraries(compare_thin_plate PRIVATE vfsd::methods vfsd::sweep)

enable_testing()
add_test(NAME deform_two_polygons COMMAND deform_two_polygons ${CMAKE_CURRENT_BINARY_DIR}/two_polygons.off)
add_test(NAME compare_thin_plate COMMAND compare_thin_plate)
set_tests_properties(compare_thin_plate PROPERTIES PASS_REGULAR_EXPRESSION "thin-plate +1\\.00")
