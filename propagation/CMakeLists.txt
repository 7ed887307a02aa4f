# uwb::propagation: odometry propagation of anchors between calibrations (DDS-free, planar).
add_library(uwb_propagation STATIC
  src/planar_gauge.cpp
  src/heading_fit.cpp
  src/odometry.cpp
  src/rotation_moments.cpp
  src/anchor_propagator.cpp
)
add_library(uwb::propagation ALIAS uwb_propagation)
target_include_directories(uwb_propagation
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_propagation PUBLIC Eigen3::Eigen)
target_compile_features(uwb_propagation PUBLIC cxx_std_17)
uwb_warnings(uwb_propagation)
