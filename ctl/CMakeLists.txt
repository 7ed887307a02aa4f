# uwb_ctl: the operator's client (calibrate, echo) on the contract's DDS topics, and ROS 2 bags
# (record, play, recalibrate: thin shells over uwb::bag, and over uwb::calibration for recalibrate).
add_executable(uwb_ctl
  src/main.cpp
  src/ctl_options.cpp
  src/message_format.cpp
  src/calibrate_command.cpp
  src/echo_command.cpp
  src/bag_topics.cpp
  src/bag_types.cpp
  src/bag_qos.cpp
  src/record_command.cpp
  src/play_command.cpp
  src/recalibrate_command.cpp)
target_link_libraries(uwb_ctl PRIVATE uwb_dds uwb_app uwb_bag uwb_calibrator_node CLI11::CLI11 spdlog::spdlog)
uwb_warnings(uwb_ctl)
