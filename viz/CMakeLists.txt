# uwb::viz: anchor maps and tag fixes as ROS 2's visualisation messages (tf2_msgs/msg/TFMessage,
# visualization_msgs/msg/MarkerArray). Pure conversions without DDS entities: the calibrator and
# localizer nodes call them and publish (docs/interfaces.md, TF frames and RViz markers).
add_library(uwb_viz STATIC
  src/anchor_markers.cpp
  src/covariance_ellipsoid.cpp
  src/frames.cpp
  src/rate_limiter.cpp
  src/transforms.cpp)
add_library(uwb::viz ALIAS uwb_viz)
target_include_directories(uwb_viz PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_viz PUBLIC uwb_msgs Eigen3::Eigen)
target_compile_features(uwb_viz PUBLIC cxx_std_17)
uwb_warnings(uwb_viz)
