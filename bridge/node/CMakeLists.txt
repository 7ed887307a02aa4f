# The uwb_bridge participant: a thin DDS shell around uwb::bridge_io.
add_library(uwb_bridge_node STATIC src/bridge_node.cpp)
add_library(uwb::bridge ALIAS uwb_bridge_node)
target_include_directories(uwb_bridge_node PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_bridge_node PUBLIC uwb_bridge_config uwb_dds spdlog::spdlog)
uwb_warnings(uwb_bridge_node)

add_executable(uwb_bridge src/main.cpp)
target_link_libraries(uwb_bridge PRIVATE uwb_bridge_node)
uwb_warnings(uwb_bridge)
