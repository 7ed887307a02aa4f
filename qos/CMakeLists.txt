# Deployment-file loader (yaml-cpp) and the Fast DDS XML QoS profiles.
add_library(uwb_config STATIC src/deployment.cpp src/security_config.cpp)
add_library(uwb::config ALIAS uwb_config)
target_include_directories(uwb_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_config PUBLIC yaml-cpp Eigen3::Eigen)
uwb_warnings(uwb_config)

# The profiles file ships next to the binaries, so participants find it without the source tree.
configure_file(uwb_profiles.xml ${CMAKE_BINARY_DIR}/share/uwb_autocal/uwb_profiles.xml COPYONLY)
set(UWB_DEFAULT_PROFILES_BUILD ${CMAKE_BINARY_DIR}/share/uwb_autocal/uwb_profiles.xml CACHE INTERNAL "")
