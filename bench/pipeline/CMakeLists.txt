# bench_pipeline: ranges -> uwb_localizer process -> TagFix latency beside the pipe floor, raw Fast DDS
# and the uwb::dds layer.
if(TARGET uwb_localizer AND TARGET uwb_test_support)
  add_executable(bench_pipeline pipeline_latency.cpp raw_dds.cpp pipe_floor.cpp)
  target_link_libraries(bench_pipeline PRIVATE uwb_dds uwb_test_support CLI11::CLI11)
  uwb_warnings(bench_pipeline)
  add_dependencies(bench_pipeline uwb_localizer)
endif()
