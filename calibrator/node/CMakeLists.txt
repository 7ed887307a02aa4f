# The uwb_calibrator participant: a thin DDS shell around uwb::calibration.
add_library(uwb_calibrator_node STATIC src/anchor_viz.cpp src/calibrator_node.cpp src/coordinator.cpp src/map_message.cpp src/odometry_link.cpp
  src/origin_device_watch.cpp src/calibrator_health.cpp
  src/state_file.cpp src/round_pairs.cpp src/map_keeper.cpp src/node_options.cpp)
add_library(uwb::calibrator ALIAS uwb_calibrator_node)
target_include_directories(uwb_calibrator_node PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_calibrator_node PUBLIC uwb_calibration uwb_propagation uwb_dds uwb_viz spdlog::spdlog yaml-cpp)
uwb_warnings(uwb_calibrator_node)

add_executable(uwb_calibrator src/main.cpp)
target_link_libraries(uwb_calibrator PRIVATE uwb_calibrator_node)
uwb_warnings(uwb_calibrator)
