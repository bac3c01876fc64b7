# The method registry (one table of every method: name, kind, options, factory). It sits above the
# method modules so the tool, the experiments' callers, the benches and the tests build methods one way.
set(methods_public_deps vfsd_deform)
set(methods_private_deps vfsd_metrics)  # the fold criterion of vfsd-refined (refinable_fold_faces)
set(methods_defs "")
if(TARGET vfsd_baselines)
  list(APPEND methods_private_deps vfsd_baselines)
  list(APPEND methods_defs VFSD_HAVE_BASELINES)
endif()
if(TARGET vfsd_gpu)
  list(APPEND methods_private_deps vfsd_gpu)
  list(APPEND methods_defs VFSD_HAVE_GPU)
endif()
vfsd_library(vfsd_methods
  SOURCES method_registry.cpp
  PUBLIC_DEPS ${methods_public_deps}
  PRIVATE_DEPS ${methods_private_deps})
target_compile_definitions(vfsd_methods PRIVATE ${methods_defs})
