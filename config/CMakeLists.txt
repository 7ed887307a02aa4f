# The deployment-file loader (yaml-cpp): uwb::config, headers uwb/config/.
add_library(uwb_config STATIC src/deployment.cpp src/security_config.cpp)
add_library(uwb::config ALIAS uwb_config)
# uwb/bridge/device_kind.hpp (header-only): the device kinds are the bridge's.
target_include_directories(uwb_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/bridge/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_config PUBLIC yaml-cpp Eigen3::Eigen)
uwb_warnings(uwb_config)
