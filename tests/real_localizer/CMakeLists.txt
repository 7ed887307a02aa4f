# Real-data regression: recorded runs with truth (tests/data/real) replayed through
# uwb::localization. The data are read from the source tree at test time.
# The recorded runs' reader, compiled once for both executables.
add_library(uwb_real_localizer_data STATIC real_data.cpp)
target_include_directories(uwb_real_localizer_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uwb_real_localizer_data PUBLIC uwb::localization)
uwb_warnings(uwb_real_localizer_data)

add_executable(test_real_localizer replay.cpp lias_static_test.cpp)
target_compile_definitions(test_real_localizer PRIVATE
  UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
target_link_libraries(test_real_localizer PRIVATE uwb_real_localizer_data GTest::gtest_main)
uwb_warnings(test_real_localizer)
gtest_discover_tests(test_real_localizer DISCOVERY_TIMEOUT 60)

# The same run through the real uwb_localizer process over loopback DDS (domain 113).
if(UWB_WITH_DDS AND TARGET uwb_localizer AND TARGET uwb_test_support)
  add_executable(test_real_localizer_dds lias_dds_test.cpp)
  target_compile_definitions(test_real_localizer_dds PRIVATE
    UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
  target_link_libraries(test_real_localizer_dds PRIVATE uwb_real_localizer_data uwb_dds uwb_test_support
                        GTest::gtest_main)
  add_dependencies(test_real_localizer_dds uwb_localizer)
  uwb_warnings(test_real_localizer_dds)
  gtest_discover_tests(test_real_localizer_dds DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS integration TIMEOUT 120)
endif()
