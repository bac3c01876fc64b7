vfsd_library(vfsd_core SOURCES atomic_file.cpp huge_pages.cpp statistics.cpp)
