# Google Benchmark targets, one folder per component, and the pipeline benchmark executable;
# `make bench` runs them (scripts/bench.sh) and writes docs/performance.md.
uwb_add_if_present(calibrator)
uwb_add_if_present(localizer)
if(UWB_WITH_DDS)
  uwb_add_if_present(pipeline)
endif()
