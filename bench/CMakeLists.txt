# Google Benchmark targets, one folder per component, and the pipeline benchmark executable;
# `make bench` runs them (scripts/bench.sh) and writes docs/performance.md.
uwb_add_if_present(calibrator)
uwb_add_if_present(localizer)
if(UWB_WITH_DDS)
  uwb_add_if_present(pipeline)
  uwb_add_if_present(calibration)  # START -> AnchorMap through the real uwb_calibrator
  uwb_add_if_present(scale)        # 64 anchors x 1000 tags at 10 Hz; the long load run
endif()
