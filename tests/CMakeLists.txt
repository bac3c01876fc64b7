foreach(module core mesh field deform scenario metrics baselines gpu methods render sweep apps datasets
               reliability scripts package)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST VFSD_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
