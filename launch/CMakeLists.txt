# uwb_launch: the supervisor of a deployment's processes and the demo report.
add_library(uwb_launch_core STATIC
  src/launch_plan.cpp
  src/supervisor.cpp
  src/ground_truth_log.cpp
  src/gauge_frame.cpp
  src/demo_analysis.cpp
  src/demo_report.cpp
  src/progress_view.cpp
  src/demo_monitor.cpp)
target_include_directories(uwb_launch_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uwb_launch_core PUBLIC uwb_config uwb_dds Eigen3::Eigen spdlog::spdlog)
uwb_warnings(uwb_launch_core)

add_executable(uwb_launch src/main.cpp)
target_link_libraries(uwb_launch PRIVATE uwb_launch_core uwb_app CLI11::CLI11)
target_compile_definitions(uwb_launch PRIVATE UWB_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_demo.py")
uwb_warnings(uwb_launch)
