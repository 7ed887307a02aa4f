# bench_scale: anchors x tags at a rate through the real uwb_sim -> uwb_bridge -> uwb_localizer
# processes, with CPU and resident memory per process (`make bench` runs 60 s, `make bench-load` 600 s).
if(TARGET uwb_localizer AND TARGET uwb_bridge AND TARGET uwb_sim AND TARGET uwb_test_support)
  add_executable(bench_scale bench_scale.cpp scale_deployment.cpp proc_sampler.cpp fix_tally.cpp fix_subscriber.cpp
                             scale_report.cpp)
  target_link_libraries(bench_scale PRIVATE uwb_dds uwb_test_support CLI11::CLI11 spdlog::spdlog Eigen3::Eigen)
  target_include_directories(bench_scale PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(bench_scale PRIVATE UWB_SCALE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_scale.py")
  uwb_warnings(bench_scale)
  add_dependencies(bench_scale uwb_localizer uwb_bridge uwb_sim)
endif()
