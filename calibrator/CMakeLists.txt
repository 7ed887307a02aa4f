# uwb::calibration: anchor self-calibration from inter-anchor ranges (DDS-free).
add_library(uwb_calibration STATIC
  src/ambiguity.cpp
  src/calibrator.cpp
  src/near_planar.cpp
  src/carried_offsets.cpp
  src/consensus_starts.cpp
  src/crlb.cpp
  src/dense_solver.cpp
  src/frame_model.cpp
  src/geometry_checks.cpp
  src/graph_checks.cpp
  src/map_adjustment.cpp
  src/map_belief.cpp
  src/map_frame.cpp
  src/map_refiner.cpp
  src/map_trial.cpp
  src/map_summary.cpp
  src/mds_start.cpp
  src/measurements.cpp
  src/paper_start.cpp
  src/paper_solver.cpp
  src/relocalization.cpp
  src/robust_search.cpp
  src/round_preparation.cpp
  src/suspect_places.cpp
)
add_library(uwb::calibration ALIAS uwb_calibration)
target_include_directories(uwb_calibration
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The refiner and the map trial fix tag updates with the localizer's solver (DDS-free as well; its
# options are in map_trial.hpp, hence public).
target_link_libraries(uwb_calibration PUBLIC Eigen3::Eigen uwb::localization PRIVATE Ceres::ceres)
target_compile_features(uwb_calibration PUBLIC cxx_std_17)
uwb_warnings(uwb_calibration)
