add_executable(test_localizer
  test_accuracy.cpp
  test_outliers.cpp
)
target_link_libraries(test_localizer PRIVATE uwb::localization GTest::gtest_main)
uwb_warnings(test_localizer)
gtest_discover_tests(test_localizer DISCOVERY_TIMEOUT 60)
