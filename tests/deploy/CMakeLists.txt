# Deployment tests: several hosts in network namespaces (multicast discovery, Discovery Server),
# the container /dev/shm trap, and the Dockerfile/compose file as far as a machine without a
# container engine can check them. The namespace tests need root; without it they report SKIPPED
# (exit 77). Domain ids: tests/support/domains.hpp (deploy 180-189).
if(NOT (TARGET uwb_sim AND TARGET uwb_bridge AND TARGET uwb_calibrator AND TARGET uwb_localizer
        AND TARGET uwb_ctl AND TARGET uwb_launch))
  return()
endif()

set(_deploy_env "UWB_BIN_DIR=${CMAKE_BINARY_DIR}/bin" "UWB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
function(uwb_deploy_test name script)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${_deploy_env}" SKIP_RETURN_CODE 77
                       LABELS "deploy;netns;slow;integration" TIMEOUT 120)
endfunction()

# Keep in step with tests/support/domains.hpp (kDeploy*).
uwb_deploy_test(Deploy.SeveralHostsMulticast several_hosts_test.sh multicast 180)
uwb_deploy_test(Deploy.SeveralHostsDiscoveryServer several_hosts_test.sh discovery_server 181)
uwb_deploy_test(Deploy.ShmTrapSharedMemoryProfileDetected shm_trap_test.sh shared_memory 182)
uwb_deploy_test(Deploy.ShmTrapUdpOnlyWorks shm_trap_test.sh udp_only 183)
uwb_deploy_test(Deploy.ShmTrapDefaultProfileWorks shm_trap_test.sh default 184)
# Localizer shards on three hosts, one killed and started again (issue #27; 188: the short run,
# 189: the issue's 600 tags for 60 s, run by hand).
if(UWB_BUILD_BENCH)  # bench_scale (bench/scale) runs it; bench/ is added after tests/
  uwb_deploy_test(Deploy.ShardsOnThreeHostsTakeOver shard_hosts_test.sh 188)
endif()

# The trap detector itself, in one process (fast; not netns).
add_executable(test_shared_memory_check shared_memory_check_test.cpp)
target_include_directories(test_shared_memory_check PRIVATE ${PROJECT_SOURCE_DIR}/dds/src)
target_link_libraries(test_shared_memory_check PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
uwb_warnings(test_shared_memory_check)
# One label (gtest_discover_tests splits a list value; see tests/faults/CMakeLists.txt).
gtest_discover_tests(test_shared_memory_check DISCOVERY_TIMEOUT 60 PROPERTIES LABELS deploy TIMEOUT 60)

# What a container engine cannot check in the container files (scripts/check_dockerfile.py); the
# image and the compose deployment themselves: `make test-containers` (scripts/test_containers.sh).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Deploy.ContainerFilesCheck
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_dockerfile.py
                   --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(Deploy.ContainerFilesCheck PROPERTIES LABELS "deploy" TIMEOUT 120)
endif()

add_custom_target(uwb_deploy_test_programs)
add_dependencies(uwb_deploy_test_programs uwb_sim uwb_bridge uwb_calibrator uwb_localizer uwb_ctl uwb_launch)
