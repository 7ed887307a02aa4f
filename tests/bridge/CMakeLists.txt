# Tests of uwb::bridge_io: parsers from the contract's formats, sessions with scripted bytes and
# times, serial I/O and device runners on real pseudo-terminals.
function(uwb_bridge_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE uwb_bridge_io GTest::gtest_main)
  uwb_bridge_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

uwb_bridge_test(bridge_parser_tests
  line_buffer_test.cpp
  tiers_parser_test.cpp
  pans_shell_parser_test.cpp
  pans_tlv_parser_test.cpp)

uwb_bridge_test(bridge_session_tests
  tiers_session_test.cpp
  pans_shell_session_test.cpp
  pans_tlv_session_test.cpp
  device_settings_test.cpp)

uwb_bridge_test(bridge_serial_tests
  serial_port_test.cpp
  device_runner_test.cpp)

if(TARGET uwb_bridge_config)
  uwb_bridge_test(bridge_config_tests from_deployment_test.cpp)
  target_link_libraries(bridge_config_tests PRIVATE uwb_bridge_config)
endif()
