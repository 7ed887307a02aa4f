# uwb_ctl: the operator's client (calibrate, echo) on the contract's DDS topics.
add_executable(uwb_ctl
  src/main.cpp
  src/ctl_options.cpp
  src/message_format.cpp
  src/calibrate_command.cpp
  src/echo_command.cpp)
target_link_libraries(uwb_ctl PRIVATE uwb_dds uwb_app CLI11::CLI11 spdlog::spdlog)
uwb_warnings(uwb_ctl)
