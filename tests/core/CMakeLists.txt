vfsd_test(vfsd_core_test SOURCES atomic_file_test.cpp errors_test.cpp statistics_test.cpp json_path_test.cpp
          progress_test.cpp
          DEPS vfsd_core)
