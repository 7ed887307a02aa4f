# uwb::localization — DDS-free tag multilateration (linear fix, Gauss-Newton, outlier rejection,
# the tag's range offset and its tracker).
add_library(uwb_localization STATIC
  src/anchor_offset_learner.cpp
  src/chi_square.cpp
  src/crlb.cpp
  src/localizer.cpp
  src/options.cpp
  src/range_set.cpp
  src/shape_covariance.cpp
  src/tag_offset_tracker.cpp
  src/tag_pipeline.cpp
)
add_library(uwb::localization ALIAS uwb_localization)
target_include_directories(uwb_localization
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(uwb_localization PUBLIC Eigen3::Eigen)
target_compile_features(uwb_localization PUBLIC cxx_std_17)
uwb_warnings(uwb_localization)
