# Real-data regression: recorded runs with truth (tests/data/real) replayed through
# uwb::localization. The data are read from the source tree at test time.
add_executable(test_real_localizer real_data.cpp replay.cpp lias_static_test.cpp)
target_compile_definitions(test_real_localizer PRIVATE
  UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
target_link_libraries(test_real_localizer PRIVATE uwb::localization GTest::gtest_main)
uwb_warnings(test_real_localizer)
gtest_discover_tests(test_real_localizer DISCOVERY_TIMEOUT 60)

# The same run through the real uwb_localizer process over loopback DDS (domain 113).
if(UWB_WITH_DDS AND TARGET uwb_localizer AND TARGET uwb_test_support)
  add_executable(test_real_localizer_dds real_data.cpp lias_dds_test.cpp)
  target_compile_definitions(test_real_localizer_dds PRIVATE
    UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
  target_link_libraries(test_real_localizer_dds PRIVATE uwb::localization uwb_dds uwb_test_support
                        GTest::gtest_main)
  add_dependencies(test_real_localizer_dds uwb_localizer)
  uwb_warnings(test_real_localizer_dds)
  gtest_discover_tests(test_real_localizer_dds DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS integration TIMEOUT 120)
endif()

# Issue #25 on real robots: TIERS robots as anchors (calibrated from their own ranges) and tags,
# with the options the calibrator and localizer nodes derive from a deployment.
if(TARGET uwb_real_data AND TARGET uwb_calibrator_node AND TARGET uwb_localizer_node)
  add_executable(test_real_tiers_tags real_data.cpp replay.cpp tiers_tags.cpp tiers_scoring.cpp
                 tiers_robots_test.cpp)
  target_compile_definitions(test_real_tiers_tags PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
  target_link_libraries(test_real_tiers_tags PRIVATE uwb_real_data uwb_calibrator_node uwb_localizer_node
                        uwb_test_support GTest::gtest_main)
  uwb_warnings(test_real_tiers_tags)
  gtest_discover_tests(test_real_tiers_tags DISCOVERY_TIMEOUT 60)
endif()
