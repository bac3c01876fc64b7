# The `vfsd` Python module (README "Using the testbed as a library"): build/python/vfsd.cpython-*.so,
# built against Debian's pybind11 (pybind11-dev) for Debian's /usr/bin/python3, which has numpy.
# Use: PYTHONPATH=build/python /usr/bin/python3 -c "import vfsd; print(vfsd.method_names())"
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # the python3 on PATH may be another one, without numpy
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no LTO (the link of the whole testbed with -flto costs minutes on two cores).
pybind11_add_module(vfsd_python MODULE NO_EXTRAS vfsd_module.cpp)
target_link_libraries(vfsd_python PRIVATE vfsd_sweep vfsd_problem vfsd_methods vfsd_metrics vfsd_mesh_io)
vfsd_target_settings(vfsd_python)
set_target_properties(vfsd_python PROPERTIES OUTPUT_NAME vfsd CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

if(VFSD_BUILD_TESTS)
  # pytest (python3-pytest) on python/tests with the module on PYTHONPATH.
  add_test(NAME python_pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES LABELS python TIMEOUT 600
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VFSD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
