# Tests of uwb::calibration: CRLB, refusals, frames, and seeded Monte-Carlo accuracy.
add_executable(calibrator_tests
  accuracy_test.cpp
  bias_test.cpp
  crlb_test.cpp
  frame_test.cpp
  map_refiner_test.cpp
  mobile_test.cpp
  near_planar_test.cpp
  nlos_test.cpp
  refusal_test.cpp
)
target_include_directories(calibrator_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(calibrator_tests PRIVATE uwb::calibration GTest::gtest_main)
uwb_warnings(calibrator_tests)
gtest_discover_tests(calibrator_tests DISCOVERY_TIMEOUT 60)

# The calibrator participant's DDS-free parts: its protocol (coordinator), diagnostics, origin watch,
# the map keeper and the state file.
add_executable(calibrator_node_tests coordinator_test.cpp origin_device_watch_test.cpp calibrator_health_test.cpp
  map_keeper_test.cpp)
target_link_libraries(calibrator_node_tests PRIVATE uwb_calibrator_node GTest::gtest_main)
uwb_warnings(calibrator_node_tests)
gtest_discover_tests(calibrator_node_tests DISCOVERY_TIMEOUT 60)
# Not in a unity batch: file-local helpers named like the other files' (t0).
set_source_files_properties(origin_device_watch_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
