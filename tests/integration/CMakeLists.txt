# Integration tests: real processes of build/bin over loopback DDS, one domain id per test.
# uwb_integration_test(name [COST n] sources...): COST makes ctest start a long test early (it has
# no cost data on a fresh clone), so that it does not run alone at the end.
function(uwb_integration_test name)
  cmake_parse_arguments(ARG "" "COST" "" ${ARGN})
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
  uwb_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120 COST ${ARG_COST})
endfunction()

if(TARGET uwb_localizer)
  uwb_integration_test(test_localizer_e2e localizer_e2e_test.cpp)
  add_dependencies(test_localizer_e2e uwb_localizer)
  # Run alone (RUN_SERIAL, about 16 s in all): the hand-back is bounded at 10 updates missing at
  # 600 updates/s (17 ms of traffic), and with three other tests on the 2 cores the restarted
  # shard's discovery alone can take longer (15 missing measured so).
  add_executable(test_localizer_shards localizer_shards_test.cpp)
  target_link_libraries(test_localizer_shards PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
  uwb_warnings(test_localizer_shards)
  gtest_discover_tests(test_localizer_shards DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE)
  add_dependencies(test_localizer_shards uwb_localizer)
endif()

if(TARGET uwb_calibrator)
  uwb_integration_test(test_calibrator_e2e calibrator_e2e_test.cpp)
  add_dependencies(test_calibrator_e2e uwb_calibrator)
  if(TARGET uwb_real_data)
    uwb_integration_test(test_calibrator_real_round calibrator_real_round_test.cpp)
    target_link_libraries(test_calibrator_real_round PRIVATE uwb_real_data yaml-cpp)
    target_compile_definitions(test_calibrator_real_round PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
    add_dependencies(test_calibrator_real_round uwb_calibrator)
  endif()
endif()

if(TARGET uwb_calibrator AND TARGET uwb_localizer)
  uwb_integration_test(test_odometry_e2e odometry_e2e_test.cpp)
  add_dependencies(test_odometry_e2e uwb_calibrator uwb_localizer)
endif()

if(TARGET uwb_bridge AND TARGET uwb_sim)
  # Its unplug-replug test takes ~40 s: started early.
  uwb_integration_test(test_bridge_e2e COST 100 bridge_e2e_test.cpp)
  add_dependencies(test_bridge_e2e uwb_bridge uwb_sim)
endif()

# uwb_launch and uwb_ctl (launch/, ctl/): the supervisor, the operator client, the short demo.
if(TARGET uwb_launch AND TARGET uwb_calibrator AND TARGET uwb_localizer)
  uwb_integration_test(test_demo_launch_supervisor demo_launch_supervisor_test.cpp)
  add_dependencies(test_demo_launch_supervisor uwb_launch uwb_calibrator uwb_localizer)
endif()
if(TARGET uwb_ctl AND TARGET uwb_calibrator)
  uwb_integration_test(test_demo_ctl demo_ctl_test.cpp)
  add_dependencies(test_demo_ctl uwb_ctl uwb_calibrator)
endif()
if(TARGET uwb_launch AND TARGET uwb_sim AND TARGET uwb_calibrator AND TARGET uwb_localizer)
  add_executable(test_demo_short demo_short_test.cpp)
  target_link_libraries(test_demo_short PRIVATE uwb_test_support Eigen3::Eigen GTest::gtest_main)
  uwb_warnings(test_demo_short)
  # One test of ~15 s: add_test, so that it can carry the label "slow" too.
  add_test(NAME DemoShort.CalibratesLocalizesAndReports COMMAND test_demo_short)
  set_tests_properties(DemoShort.CalibratesLocalizesAndReports PROPERTIES LABELS "integration;slow" TIMEOUT 120)
  add_dependencies(test_demo_short uwb_launch uwb_sim uwb_calibrator uwb_localizer)
  if(TARGET uwb_bridge)
    add_dependencies(test_demo_short uwb_bridge)
  endif()
endif()

# Issue #21: a START held while the origin's device is unplugged; launches that share nothing.
if(TARGET uwb_launch AND TARGET uwb_sim AND TARGET uwb_bridge AND TARGET uwb_calibrator AND TARGET uwb_ctl)
  uwb_integration_test(test_launch_isolation launch_isolation_test.cpp)
  add_dependencies(test_launch_isolation uwb_launch uwb_sim uwb_bridge uwb_calibrator uwb_localizer uwb_ctl)
endif()

if(TARGET uwb_bridge_node AND TARGET uwb_calibrator_node AND TARGET uwb_localizer_node AND TARGET uwb_sim)
  uwb_integration_test(test_in_process in_process_test.cpp)
  target_link_libraries(test_in_process PRIVATE uwb_bridge_node uwb_calibrator_node uwb_localizer_node)
  add_dependencies(test_in_process uwb_sim uwb_bridge uwb_calibrator uwb_localizer)
endif()
