vfsd_library(vfsd_core SOURCES atomic_file.cpp process_environment.cpp statistics.cpp json_path.cpp progress.cpp
             PUBLIC_DEPS nlohmann_json::nlohmann_json)
