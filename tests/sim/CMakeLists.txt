# Tests of the simulated world and the DWM1001 emulator.
add_executable(uwb_sim_world_test
  test_ranging.cpp
  test_motion.cpp
  test_world.cpp
  test_ground_truth.cpp)
target_link_libraries(uwb_sim_world_test PRIVATE uwb_sim_world GTest::gtest_main)
uwb_warnings(uwb_sim_world_test)
gtest_discover_tests(uwb_sim_world_test DISCOVERY_TIMEOUT 60)
