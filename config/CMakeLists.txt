# The deployment-file loader and the one YAML reader (yaml-cpp; yaml_reader.hpp): uwb::config, headers uwb/config/.
# uwb::config_vocabulary: the header folder alone (the deployment's vocabulary, e.g. the device kinds of
# device_kind.hpp), for libraries that name it without loading a file (the bridge's parsers).
add_library(uwb_config_vocabulary INTERFACE)
add_library(uwb::config_vocabulary ALIAS uwb_config_vocabulary)
target_include_directories(uwb_config_vocabulary INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)

add_library(uwb_config STATIC src/deployment.cpp src/security_config.cpp src/yaml_reader.cpp)
add_library(uwb::config ALIAS uwb_config)
target_link_libraries(uwb_config PUBLIC uwb_config_vocabulary yaml-cpp Eigen3::Eigen)
uwb_warnings(uwb_config)
