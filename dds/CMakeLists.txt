# Thin RAII layer over Fast DDS shared by every participant: participant and topic ownership,
# typed writers and readers created from the XML profiles by name, ROS 2 topic names.
file(READ ${PROJECT_SOURCE_DIR}/qos/uwb_profiles.xml UWB_PROFILES_XML)
configure_file(src/builtin_profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/qos/uwb_profiles.xml)

add_library(uwb_dds STATIC
  src/participant.cpp
  src/topics.cpp
  src/stamp.cpp
  src/participant_options.cpp
  src/shared_memory_check.cpp
  src/security_properties.cpp
  src/status_text.cpp
  src/diagnostics.cpp
  src/node_main.cpp
  src/tag_shards.cpp
  src/tag_shard_filter.cpp
  src/presence.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp)
add_library(uwb::dds ALIAS uwb_dds)
target_include_directories(uwb_dds
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(uwb_dds PUBLIC uwb_msgs uwb_config uwb_app fastrtps fastcdr Threads::Threads)
uwb_warnings(uwb_dds)
