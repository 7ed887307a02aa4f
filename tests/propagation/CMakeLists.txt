add_executable(uwb_propagation_test
  propagator_consistency_test.cpp
  propagator_trigger_test.cpp
  propagator_input_test.cpp
  odometry_test.cpp
  rotation_moments_test.cpp)
target_link_libraries(uwb_propagation_test PRIVATE uwb_propagation GTest::gtest_main)
uwb_warnings(uwb_propagation_test)
gtest_discover_tests(uwb_propagation_test DISCOVERY_TIMEOUT 60)
