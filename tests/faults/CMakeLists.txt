# Faults: bad input where it enters (over DDS to the real nodes, bad deployment files to every
# executable) and kill -9 of each participant under uwb_launch. Real processes of build/bin.
function(uwb_faults_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
  uwb_warnings(${name})
endfunction()

if(TARGET uwb_calibrator AND TARGET uwb_localizer)
  uwb_faults_test(test_faults_node_input node_input_test.cpp summary_line.hpp)
  add_dependencies(test_faults_node_input uwb_calibrator uwb_localizer)
  # The nodes' threads (DDS callbacks, the calibrator's timer): `ctest -L threads` (make test-tsan)
  # must find them. One label: gtest_discover_tests (CMake 3.25) splits a list value, and then
  # "faults" becomes a property name and only "integration" remains; ctest -L is a regular
  # expression, so "faults_threads" answers both -L faults and -L threads.
  gtest_discover_tests(test_faults_node_input DISCOVERY_TIMEOUT 60 PROPERTIES LABELS faults_threads TIMEOUT 300)
endif()

if(TARGET uwb_bridge AND TARGET uwb_sim)
  uwb_faults_test(test_faults_bridge_commands bridge_commands_test.cpp summary_line.hpp)
  add_dependencies(test_faults_bridge_commands uwb_bridge uwb_sim)
  gtest_discover_tests(test_faults_bridge_commands DISCOVERY_TIMEOUT 60 PROPERTIES LABELS faults_threads TIMEOUT 300)
endif()

if(TARGET uwb_bridge AND TARGET uwb_calibrator AND TARGET uwb_localizer AND TARGET uwb_sim AND TARGET uwb_launch)
  uwb_faults_test(test_faults_deployment_files deployment_files_test.cpp)
  add_dependencies(test_faults_deployment_files uwb_bridge uwb_calibrator uwb_localizer uwb_sim uwb_launch)
  gtest_discover_tests(test_faults_deployment_files DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "faults" TIMEOUT 120)

  # kill -9 of every participant, 10 times each, under the supervisor: ~80 s, one add_test so that
  # it carries the label "slow".
  uwb_faults_test(test_faults_kill kill_test.cpp)
  add_dependencies(test_faults_kill uwb_bridge uwb_calibrator uwb_localizer uwb_sim uwb_launch)
  # It found that a participant restarted after kill -9 often never heard from its peers over
  # Fast DDS 2.9's shared memory; our default participant profile is UDPv4 only since.
  add_test(NAME FaultsKill.EveryParticipantTenTimes COMMAND test_faults_kill)
  # COST: the longest test starts first, so that it is not the last one running (no cost data on a
  # fresh clone; ctest runs 4 at once, make test).
  set_tests_properties(FaultsKill.EveryParticipantTenTimes PROPERTIES LABELS "integration;faults;slow" TIMEOUT 300
                       COST 1000)
endif()
