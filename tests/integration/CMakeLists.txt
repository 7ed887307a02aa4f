# Integration tests: real processes of build/bin over loopback DDS, one domain id per test.
function(uwb_integration_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
  uwb_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120)
endfunction()

if(TARGET uwb_localizer)
  uwb_integration_test(test_localizer_e2e localizer_e2e_test.cpp)
  add_dependencies(test_localizer_e2e uwb_localizer)
endif()

if(TARGET uwb_calibrator)
  uwb_integration_test(test_calibrator_e2e calibrator_e2e_test.cpp)
  add_dependencies(test_calibrator_e2e uwb_calibrator)
endif()

if(TARGET uwb_bridge AND TARGET uwb_sim)
  uwb_integration_test(test_bridge_e2e bridge_e2e_test.cpp)
  add_dependencies(test_bridge_e2e uwb_bridge uwb_sim)
endif()
