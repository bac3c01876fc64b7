# Target-scoped settings shared by every project target (never global flags).
include_guard(GLOBAL)
include(GNUInstallDirs)

function(vfsd_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(CMAKE_POSITION_INDEPENDENT_CODE)
    # PIC (VFSD_BUILD_PYTHON) would otherwise let GCC assume every global function may be interposed and
    # stop inlining them within a translation unit; nothing here is interposed.
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  if(VFSD_STRICT)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(VFSD_SANITIZE)
    # -O1 (after the build type's -O3, so it wins): ASan's recommended level, and it halves the sanitizer
    # build's compile time (measured per translation unit: 8–29 s at -O1 against 21–49 s at -O3).
    target_compile_options(${target} PUBLIC -O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# vfsd_library(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# A static library vfsd_X, also reachable as vfsd::X (an ALIAS here, the exported name of the installed
# package: cmake/VfsdPackage.cmake), with the headers of src/ on its include path (installed under
# include/). Every such library joins the package's export set (the global property VFSD_LIBRARIES).
function(vfsd_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  vfsd_target_settings(${name})
  string(REGEX REPLACE "^vfsd_" "" export_name ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name})
  add_library(vfsd::${export_name} ALIAS ${name})
  set_property(GLOBAL APPEND PROPERTY VFSD_LIBRARIES ${name})
endfunction()

# vfsd_test(NAME SOURCES ... DEPS ...): one GoogleTest executable per module.
function(vfsd_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VFSD_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                             VFSD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vfsd_target_settings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
