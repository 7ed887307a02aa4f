# Monte Carlo accuracy / outlier / covariance tests (fixed seeds, ~1 s in RelWithAsserts) and the
# degenerate-input tests.
add_executable(test_localizer
  accuracy_test.cpp
  shape_covariance_test.cpp
  anchor_offset_learner_test.cpp
  ambiguity_test.cpp
  chi_square_test.cpp
  concurrency_test.cpp
  covariance_test.cpp
  degenerate_test.cpp
  first_update_test.cpp
  offset_test.cpp
  offset_monte_carlo_test.cpp
  outliers_test.cpp
  tag_offset_tracker_test.cpp
  tag_pipeline_test.cpp
)
target_link_libraries(test_localizer PRIVATE uwb::localization GTest::gtest_main Threads::Threads)
target_include_directories(test_localizer PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
uwb_warnings(test_localizer)
gtest_discover_tests(test_localizer DISCOVERY_TIMEOUT 60)

# Replaces global operator new to prove the hot path allocation-free: its own executable.
add_executable(test_localizer_allocation allocation_test.cpp)
target_link_libraries(test_localizer_allocation PRIVATE uwb::localization GTest::gtest_main)
uwb_warnings(test_localizer_allocation)
gtest_discover_tests(test_localizer_allocation DISCOVERY_TIMEOUT 60)

# The localizer participant's DDS-free parts.
add_executable(localizer_node_tests localizer_health_test.cpp shard_view_test.cpp shard_handover_test.cpp)
target_link_libraries(localizer_node_tests PRIVATE uwb_localizer_node GTest::gtest_main)
uwb_warnings(localizer_node_tests)
gtest_discover_tests(localizer_node_tests DISCOVERY_TIMEOUT 60)
# Not in a unity batch: file-local helpers and test-suite generators named like the other files'.
set_source_files_properties(anchor_offset_learner_test.cpp outliers_test.cpp tag_pipeline_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
