# uwb_study: the paper's evaluation offline (DDS-free), and odometry-triggered recalibration.
add_library(uwb_study_core STATIC
  src/scenario.cpp
  src/method.cpp
  src/run.cpp
  src/statistics.cpp
  src/report.cpp
)
target_include_directories(uwb_study_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(uwb_study_core PUBLIC uwb_calibration uwb_localization uwb_sim_world uwb_propagation
                      Eigen3::Eigen)
uwb_warnings(uwb_study_core)

add_executable(uwb_study src/main.cpp)
target_link_libraries(uwb_study PRIVATE uwb_study_core CLI11::CLI11)
uwb_warnings(uwb_study)
