# Tests of the simulated world and the DWM1001 emulator.
add_executable(uwb_sim_world_test
  ranging_test.cpp
  dwm1001_test.cpp
  motion_test.cpp
  world_test.cpp
  ground_truth_test.cpp)
target_link_libraries(uwb_sim_world_test PRIVATE uwb_sim_world GTest::gtest_main)
uwb_warnings(uwb_sim_world_test)
gtest_discover_tests(uwb_sim_world_test DISCOVERY_TIMEOUT 60)

if(TARGET uwb_sim_emulator)
  # The firmware emulations and the sim: section, without ptys.
  add_executable(uwb_sim_emulator_test
    tiers_test.cpp
    pans_format_test.cpp
    pans_device_test.cpp
    scenario_test.cpp)
  target_link_libraries(uwb_sim_emulator_test PRIVATE uwb_sim_emulator GTest::gtest_main)
  target_compile_definitions(uwb_sim_emulator_test PRIVATE
    UWB_DEMO_YAML="${PROJECT_SOURCE_DIR}/deploy/demo.yaml")
  uwb_warnings(uwb_sim_emulator_test)
  gtest_discover_tests(uwb_sim_emulator_test DISCOVERY_TIMEOUT 60)

  # Over real pseudo-terminals, in process (an emulator thread: the label matches ctest -L threads).
  add_executable(uwb_sim_pty_test emulator_pty_test.cpp)
  target_link_libraries(uwb_sim_pty_test PRIVATE uwb_sim_emulator GTest::gtest_main Threads::Threads)
  uwb_warnings(uwb_sim_pty_test)
  gtest_discover_tests(uwb_sim_pty_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "pty_threads")

  # uwb_sim as a process.
  add_executable(uwb_sim_process_test uwb_sim_process_test.cpp)
  target_link_libraries(uwb_sim_process_test PRIVATE GTest::gtest_main)
  target_include_directories(uwb_sim_process_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(uwb_sim_process_test PRIVATE UWB_SIM_BINARY="$<TARGET_FILE:uwb_sim>")
  add_dependencies(uwb_sim_process_test uwb_sim)
  uwb_warnings(uwb_sim_process_test)
  gtest_discover_tests(uwb_sim_process_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "pty")
endif()

# Round trips through the bridge's parsers (bridge/, read-only for sim), when they are built.
if(TARGET uwb_sim_emulator AND TARGET uwb_bridge_io)
  add_executable(uwb_sim_bridge_roundtrip_test bridge_roundtrip_test.cpp)
  target_link_libraries(uwb_sim_bridge_roundtrip_test PRIVATE uwb_sim_emulator uwb_bridge_io
                        GTest::gtest_main Threads::Threads)
  uwb_warnings(uwb_sim_bridge_roundtrip_test)
  gtest_discover_tests(uwb_sim_bridge_roundtrip_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "pty_threads")
endif()
