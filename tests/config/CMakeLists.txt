add_executable(test_config deployment_test.cpp unknown_keys_test.cpp yaml_reader_test.cpp)
target_link_libraries(test_config PRIVATE uwb_config GTest::gtest_main)
target_compile_definitions(test_config PRIVATE UWB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
uwb_warnings(test_config)
gtest_discover_tests(test_config DISCOVERY_TIMEOUT 60)

# The executables themselves: status 2 and the one line, from each that reads the file.
set(_uwb_readers uwb_bridge uwb_calibrator uwb_localizer uwb_sim uwb_launch uwb_ctl)
set(_uwb_all_readers TRUE)
foreach(exe ${_uwb_readers})
  if(NOT TARGET ${exe})
    set(_uwb_all_readers FALSE)
  endif()
endforeach()
if(_uwb_all_readers)
  add_test(NAME config_unknown_key_exits_2
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/unknown_key_exits_2.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  set_tests_properties(config_unknown_key_exits_2 PROPERTIES LABELS config TIMEOUT 120)
endif()
# Not in a unity batch: file-local helpers named like deployment_test.cpp's.
set_source_files_properties(unknown_keys_test.cpp yaml_reader_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
