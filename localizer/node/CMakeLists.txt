# The uwb_localizer participant: a thin DDS shell around uwb::localization.
add_library(uwb_localizer_node STATIC src/localizer_node.cpp src/localizer_health.cpp src/tag_pose_writers.cpp
  src/tag_tf.cpp src/shard_view.cpp src/shard_serving.cpp src/shard_handover.cpp)
add_library(uwb::localizer ALIAS uwb_localizer_node)
target_include_directories(uwb_localizer_node PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_localizer_node PUBLIC uwb_localization uwb_dds uwb_viz spdlog::spdlog)
uwb_warnings(uwb_localizer_node)

add_executable(uwb_localizer src/main.cpp)
target_link_libraries(uwb_localizer PRIVATE uwb_localizer_node)
uwb_warnings(uwb_localizer)
