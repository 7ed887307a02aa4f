# Tests of uwb::bridge_io: parsers from the contract's formats, sessions with scripted bytes and
# times, serial I/O and device runners on real pseudo-terminals.
# uwb_bridge_test(name [LABELS l...] SOURCES s...)
function(uwb_bridge_test name)
  cmake_parse_arguments(T "" "" "LABELS;SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE uwb_bridge_io GTest::gtest_main)
  uwb_bridge_warnings(${name})
  if(T_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

uwb_bridge_test(bridge_parser_tests SOURCES
  line_buffer_test.cpp
  tiers_parser_test.cpp
  pans_shell_parser_test.cpp
  pans_tlv_parser_test.cpp)

uwb_bridge_test(bridge_session_tests SOURCES
  tiers_session_test.cpp
  pans_shell_session_test.cpp
  pans_tlv_session_test.cpp
  device_settings_test.cpp
  device_health_test.cpp)

# Real ptys, real time, a device thread per test and PollLoop::post() across threads.
uwb_bridge_test(bridge_serial_tests LABELS threads SOURCES
  serial_port_test.cpp
  device_runner_test.cpp)

if(TARGET uwb_bridge_config)
  uwb_bridge_test(bridge_config_tests SOURCES from_deployment_test.cpp)
  target_link_libraries(bridge_config_tests PRIVATE uwb_bridge_config)
endif()
# Not in a unity batch: each has its own file-local config() for its session type.
set_source_files_properties(pans_shell_session_test.cpp pans_tlv_session_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
