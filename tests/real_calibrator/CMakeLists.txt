# The calibrator on real DWM1001/DW1000 ranges with motion-capture truth (tests/data/real).
add_executable(real_calibrator_tests tiers_data.cpp tiers_calibration_test.cpp)
target_compile_definitions(real_calibrator_tests PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
target_link_libraries(real_calibrator_tests PRIVATE uwb::calibration uwb_config GTest::gtest_main)
uwb_warnings(real_calibrator_tests)
gtest_discover_tests(real_calibrator_tests DISCOVERY_TIMEOUT 60)
