add_executable(uwb_study_test study_ordering_test.cpp)
target_link_libraries(uwb_study_test PRIVATE uwb_study_core GTest::gtest_main)
uwb_warnings(uwb_study_test)
gtest_discover_tests(uwb_study_test DISCOVERY_TIMEOUT 60)

# The calibrator on the dwm1001 ranging model against an oracle that knows the devices' offsets.
add_executable(uwb_study_dwm1001_test dwm1001_calibration_test.cpp dwm1001_monte_carlo.cpp)
target_link_libraries(uwb_study_dwm1001_test PRIVATE uwb_calibration uwb_sim_world uwb_test_support GTest::gtest_main)
uwb_warnings(uwb_study_dwm1001_test)
gtest_discover_tests(uwb_study_dwm1001_test DISCOVERY_TIMEOUT 60)

add_executable(uwb_study_dwm1001_moving_test dwm1001_moving_test.cpp)
target_link_libraries(uwb_study_dwm1001_moving_test PRIVATE uwb_calibration uwb_sim_world uwb_test_support
                      GTest::gtest_main)
uwb_warnings(uwb_study_dwm1001_moving_test)
gtest_discover_tests(uwb_study_dwm1001_moving_test DISCOVERY_TIMEOUT 60)
