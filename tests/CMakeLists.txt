# Each component keeps its tests in a folder of its own.
include(GoogleTest)
uwb_add_if_present(support)
uwb_add_if_present(config)
uwb_add_if_present(calibrator)
uwb_add_if_present(real_calibrator)  # the calibrator on real ranges with ground truth (tests/data/real)
uwb_add_if_present(localizer)
uwb_add_if_present(real_localizer)
uwb_add_if_present(bridge)
uwb_add_if_present(sim)
uwb_add_if_present(study)
uwb_add_if_present(propagation)
uwb_add_if_present(bag)            # rosbag2 bags (uwb::bag alone; with DDS also uwb_ctl record/play/recalibrate)
if(UWB_WITH_DDS)
  uwb_add_if_present(dds)
  uwb_add_if_present(viz)          # maps and fixes as /tf transforms and RViz markers
  uwb_add_if_present(interop)
  uwb_add_if_present(integration)
  uwb_add_if_present(install)
  uwb_add_if_present(build_tree)   # a build with nothing changed does nothing
  uwb_add_if_present(security)     # DDS Security: authentication, access control, encryption
  uwb_add_if_present(faults)       # kill -9 of each participant under the supervisor, bad input
  uwb_add_if_present(deploy)       # network namespaces (several hosts), the container /dev/shm trap
endif()
