# The simulated world (DDS-free, cheap: used by the offline study and integration tests) and the
# DWM1001 emulator uwb_sim (pseudo-terminals speaking the firmware protocols of docs/interfaces.md,
# Serial protocols).

add_library(uwb_sim_world
  src/motion.cpp
  src/ranging.cpp
  src/dwm1001.cpp
  src/pair_errors.cpp
  src/world.cpp
  src/ground_truth.cpp)
add_library(uwb::sim_world ALIAS uwb_sim_world)
target_include_directories(uwb_sim_world PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(uwb_sim_world PUBLIC Eigen3::Eigen)
uwb_warnings(uwb_sim_world)

# The emulator needs the deployment file loader (qos/, target uwb_config).
if(TARGET uwb_config)
  add_library(uwb_sim_emulator
    src/scenario.cpp
    src/fault.cpp
    src/pty.cpp
    src/port_link.cpp
    src/device_port.cpp
    src/tiers_format.cpp
    src/tiers_device.cpp
    src/pans_format.cpp
    src/pans_position.cpp
    src/pans_device.cpp
    src/control_fifo.cpp
    src/deployment_writer.cpp
    src/emulator.cpp)
  add_library(uwb::sim_emulator ALIAS uwb_sim_emulator)
  target_include_directories(uwb_sim_emulator PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(uwb_sim_emulator PUBLIC uwb_sim_world uwb_config yaml-cpp
                        PRIVATE spdlog::spdlog Threads::Threads)
  uwb_warnings(uwb_sim_emulator)

  add_executable(uwb_sim main/uwb_sim.cpp)
  target_link_libraries(uwb_sim PRIVATE uwb_sim_emulator CLI11::CLI11 spdlog::spdlog)
  uwb_warnings(uwb_sim)
else()
  message(STATUS "sim: uwb_config not available yet; building uwb_sim_world only")
endif()

# What the world costs (Google Benchmark): build/bin/uwb_sim_bench
if(UWB_BUILD_BENCH AND TARGET benchmark::benchmark)
  add_executable(uwb_sim_bench bench/bench_world.cpp)
  target_link_libraries(uwb_sim_bench PRIVATE uwb_sim_world benchmark::benchmark)
  uwb_warnings(uwb_sim_bench)
endif()
