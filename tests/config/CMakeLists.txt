add_executable(test_config deployment_test.cpp unknown_keys_test.cpp)
target_link_libraries(test_config PRIVATE uwb_config GTest::gtest_main)
uwb_warnings(test_config)
gtest_discover_tests(test_config DISCOVERY_TIMEOUT 60)
