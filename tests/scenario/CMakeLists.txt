vfsd_test(vfsd_scenario_test SOURCES scenario_test.cpp DEPS vfsd_scenario)
