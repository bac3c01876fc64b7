vfsd_library(vfsd_core SOURCES atomic_file.cpp huge_pages.cpp statistics.cpp json_path.cpp progress.cpp
             PUBLIC_DEPS nlohmann_json::nlohmann_json)
