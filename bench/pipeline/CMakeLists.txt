# bench_pipeline: ranges -> uwb_localizer process -> TagFix latency beside raw Fast DDS latency.
if(TARGET uwb_localizer AND TARGET uwb_test_support)
  add_executable(bench_pipeline pipeline_latency.cpp)
  target_link_libraries(bench_pipeline PRIVATE uwb_dds uwb_test_support CLI11::CLI11)
  uwb_warnings(bench_pipeline)
  add_dependencies(bench_pipeline uwb_localizer)
endif()
