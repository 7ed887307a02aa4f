# Google Benchmark targets, one folder per component; `make bench` runs them and writes docs/performance.md.
uwb_add_if_present(calibrator)
uwb_add_if_present(localizer)
if(UWB_WITH_DDS)
  uwb_add_if_present(pipeline)
endif()
