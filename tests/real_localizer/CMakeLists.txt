# Real-data regression: recorded runs with truth (tests/data/real) replayed through
# uwb::localization. The data are read from the source tree at test time.
add_executable(test_real_localizer real_data.cpp replay.cpp test_lias_static.cpp)
target_compile_definitions(test_real_localizer PRIVATE
  UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
target_link_libraries(test_real_localizer PRIVATE uwb::localization GTest::gtest_main)
uwb_warnings(test_real_localizer)
gtest_discover_tests(test_real_localizer DISCOVERY_TIMEOUT 60)
