# Real-data regression: recorded runs with truth (tests/data/real) replayed through
# uwb::localization. The data are read from the source tree at test time.

# The recorded runs' reader, the library replay and the taped-map session, compiled once for the
# executables below.
add_library(uwb_real_localizer_data STATIC real_data.cpp replay.cpp taped_map_session.cpp taped_matrix.cpp)
target_include_directories(uwb_real_localizer_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/tests/support)  # rigid_alignment.hpp
target_link_libraries(uwb_real_localizer_data PUBLIC uwb::localization uwb::calibration)
uwb_warnings(uwb_real_localizer_data)

add_executable(test_real_localizer lias_static_test.cpp lias_taped_map_test.cpp)
target_compile_definitions(test_real_localizer PRIVATE
  UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
target_link_libraries(test_real_localizer PRIVATE uwb_real_localizer_data GTest::gtest_main)
uwb_warnings(test_real_localizer)
gtest_discover_tests(test_real_localizer DISCOVERY_TIMEOUT 60)

# The same runs through the real uwb_localizer (and uwb_calibrator) processes over loopback DDS
# (domains 113, 114, 117); the DDS side of a replay compiled once (uwb_real_localizer_dds).
if(UWB_WITH_DDS AND TARGET uwb_localizer AND TARGET uwb_test_support)
  add_library(uwb_real_localizer_dds STATIC dds_replay.cpp localizer_session.cpp)
  target_link_libraries(uwb_real_localizer_dds PUBLIC uwb_real_localizer_data uwb_dds uwb_test_support)
  uwb_warnings(uwb_real_localizer_dds)
  add_executable(test_real_localizer_dds lias_dds_test.cpp lias_taped_dds_test.cpp)
  target_compile_definitions(test_real_localizer_dds PRIVATE
    UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
  target_link_libraries(test_real_localizer_dds PRIVATE uwb_real_localizer_dds GTest::gtest_main)
  add_dependencies(test_real_localizer_dds uwb_localizer uwb_calibrator)
  uwb_warnings(test_real_localizer_dds)
  gtest_discover_tests(test_real_localizer_dds DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS integration TIMEOUT 120)
endif()

# Issue #25 on real robots: TIERS robots as anchors (calibrated from their own ranges) and tags,
# with the options the calibrator and localizer nodes derive from a deployment.
if(TARGET uwb_real_data AND TARGET uwb_calibrator_node AND TARGET uwb_localizer_node)
  add_library(uwb_tiers_case STATIC tiers_tags.cpp tiers_scoring.cpp tiers_case.cpp)
  target_compile_definitions(uwb_tiers_case PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
  target_link_libraries(uwb_tiers_case PUBLIC uwb_real_localizer_data uwb_real_data uwb_calibrator_node
                        uwb_localizer_node uwb_test_support)
  uwb_warnings(uwb_tiers_case)
  add_executable(test_real_tiers_tags tiers_robots_test.cpp)
  target_link_libraries(test_real_tiers_tags PRIVATE uwb_tiers_case GTest::gtest_main)
  uwb_warnings(test_real_tiers_tags)
  gtest_discover_tests(test_real_tiers_tags DISCOVERY_TIMEOUT 60)

  # The same through the real uwb_localizer process over loopback DDS (domain 118).
  if(UWB_WITH_DDS AND TARGET uwb_localizer)
    add_executable(test_real_tiers_tags_dds tiers_dds_test.cpp)
    target_link_libraries(test_real_tiers_tags_dds PRIVATE uwb_tiers_case uwb_real_localizer_dds GTest::gtest_main)
    add_dependencies(test_real_tiers_tags_dds uwb_localizer)
    uwb_warnings(test_real_tiers_tags_dds)
    gtest_discover_tests(test_real_tiers_tags_dds DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120)
  endif()
endif()
# Not in a unity batch: each file has its own kDomain.
set_source_files_properties(lias_taped_dds_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The taped-map matrix (seeds x dimensions, refinement on and off), a study tool: see its header.
add_executable(lias_taped_matrix lias_taped_matrix.cpp)
target_compile_definitions(lias_taped_matrix PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
target_link_libraries(lias_taped_matrix PRIVATE uwb_real_localizer_data)
uwb_warnings(lias_taped_matrix)
