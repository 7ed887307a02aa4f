# DDS Security: the security: section, and real processes with PKI-DH authentication, access
# control and AES-GCM encryption over loopback (domain ids 160-169, tests/support/domains.hpp).
# The keys are made at test time by scripts/make_security.sh (fixture uwb_security_keys), never
# committed; a test binary run by hand makes its own into a temporary folder.
# UWB_TEST_SECURITY_DIR tells the tests where: keys/ (the deployment's CA) and rogue-keys/ (another CA).
set(UWB_SEC_KEYS ${CMAKE_CURRENT_BINARY_DIR}/keys)
set(UWB_SEC_ROGUE_KEYS ${CMAKE_CURRENT_BINARY_DIR}/rogue-keys)
set(UWB_SEC_SCRIPT ${PROJECT_SOURCE_DIR}/scripts/make_security.sh)

add_test(NAME SecurityKeys.Make COMMAND bash ${UWB_SEC_SCRIPT} ${UWB_SEC_KEYS})
add_test(NAME SecurityKeys.MakeRogue COMMAND bash ${UWB_SEC_SCRIPT} ${UWB_SEC_ROGUE_KEYS})
set_tests_properties(SecurityKeys.Make SecurityKeys.MakeRogue PROPERTIES
  FIXTURES_SETUP uwb_security_keys LABELS security TIMEOUT 120)

function(uwb_security_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE UWB_MAKE_SECURITY_SCRIPT="${UWB_SEC_SCRIPT}")
  uwb_warnings(${name})
endfunction()

uwb_security_test(test_security_config security_config_test.cpp)
gtest_discover_tests(test_security_config DISCOVERY_TIMEOUT 60 PROPERTIES LABELS security)

if(TARGET uwb_calibrator AND TARGET uwb_localizer)
  uwb_security_test(test_security_dds secure_pipeline_test.cpp secure_refusal_test.cpp secure_capture_test.cpp)
  add_dependencies(test_security_dds uwb_calibrator uwb_localizer)
  # The capture tests filter tcpdump by their own domain's ports, so they could run beside others,
  # but every test here runs alone (RUN_SERIAL): Fast DDS 2.9's PKI-DH handshake between two
  # participants now and then never completes when the machine is loaded (beside FaultsKill, 4 of
  # 40 pipeline runs: one pair unmatched for 40 s, a different pair each time, no error logged),
  # and 2.9 has no property to tune its resends. Alone, they take a few seconds in all.
  gtest_discover_tests(test_security_dds DISCOVERY_TIMEOUT 60 PROPERTIES
    LABELS security TIMEOUT 120 FIXTURES_REQUIRED uwb_security_keys RUN_SERIAL TRUE
    ENVIRONMENT UWB_TEST_SECURITY_DIR=${CMAKE_CURRENT_BINARY_DIR})
endif()
