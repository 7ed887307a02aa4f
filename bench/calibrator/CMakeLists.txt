# bench_calibrator: speed of uwb::calibration (Robust, Paper) beside a naive Ceres set-up.
add_executable(bench_calibrator bench_calibrator.cpp bench_refiner.cpp naive_ceres.cpp)
target_include_directories(bench_calibrator PRIVATE ${PROJECT_SOURCE_DIR}/tests/calibrator ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_calibrator PRIVATE uwb::calibration Ceres::ceres benchmark::benchmark)
uwb_warnings(bench_calibrator)
