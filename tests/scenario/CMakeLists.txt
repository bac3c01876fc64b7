vfsd_test(vfsd_scenario_test SOURCES scenario_test.cpp DEPS vfsd_scenario)
# The tests build JSON fixtures with nlohmann-json (the library keeps it private).
target_link_libraries(vfsd_scenario_test PRIVATE nlohmann_json::nlohmann_json)
