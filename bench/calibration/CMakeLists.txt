# bench_calibration: START -> AnchorMap through the real uwb_calibrator (and uwb_sim + uwb_bridge).
if(TARGET uwb_calibrator AND TARGET uwb_test_support)
  add_executable(bench_calibration calibration_latency.cpp calibration_probe.cpp bench_deployment.cpp)
  target_include_directories(bench_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tests/calibrator
                                                       ${PROJECT_SOURCE_DIR}/tests/support
                                                       ${PROJECT_SOURCE_DIR}/bench/pipeline)
  target_link_libraries(bench_calibration PRIVATE uwb_dds uwb::calibration uwb_test_support CLI11::CLI11)
  uwb_warnings(bench_calibration)
  add_dependencies(bench_calibration uwb_calibrator)
  if(TARGET uwb_sim AND TARGET uwb_bridge)
    add_dependencies(bench_calibration uwb_sim uwb_bridge)
  endif()
endif()
