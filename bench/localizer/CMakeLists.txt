add_executable(bench_localizer bench_localizer.cpp)
target_link_libraries(bench_localizer PRIVATE uwb::localization Ceres::ceres benchmark::benchmark)
uwb_warnings(bench_localizer)
