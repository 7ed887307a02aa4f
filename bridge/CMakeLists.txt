# The bridge's DDS-free half: DWM1001 protocol parsers, device sessions, serial I/O.
# The DDS participant (bridge/node, uwb_bridge) is a thin shell around uwb::bridge_io.

# uwb_warnings() plus what clang needs: it does not know GCC's -Wshadow=local.
function(uwb_bridge_warnings target)
  uwb_warnings(${target})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(${target} PRIVATE -Wno-unknown-warning-option)
  endif()
endfunction()

# Parsers: pure functions of the bytes. Listed apart so fuzz/ can build them instrumented.
set(UWB_BRIDGE_PARSER_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/line_buffer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/text_fields.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tiers_parser.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pans_shell_parser.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pans_tlv_parser.cpp
  CACHE INTERNAL "bridge parser sources")
# Sessions: pure state machines over the parsers.
set(UWB_BRIDGE_SESSION_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/device_status.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/range.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/session.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tiers_session.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pans_shell_session.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pans_tlv_session.cpp
  CACHE INTERNAL "bridge session sources")
set(UWB_BRIDGE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include CACHE INTERNAL "bridge headers")

add_library(uwb_bridge_io STATIC
  ${UWB_BRIDGE_PARSER_SOURCES}
  ${UWB_BRIDGE_SESSION_SOURCES}
  src/serial_port.cpp
  src/device_runner.cpp
  src/poll_loop.cpp
  src/device_settings.cpp
  src/device_health.cpp)
add_library(uwb::bridge_io ALIAS uwb_bridge_io)
target_include_directories(uwb_bridge_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(uwb_bridge_io PUBLIC cxx_std_17)
# The device kinds are the deployment's vocabulary (uwb/config/device_kind.hpp, header-only).
target_link_libraries(uwb_bridge_io PUBLIC uwb_config_vocabulary)
uwb_bridge_warnings(uwb_bridge_io)

# DeviceSettings from a deployment file: only when the loader (qos/, target uwb_config) is there.
if(TARGET uwb_config)
  add_library(uwb_bridge_config STATIC src/from_deployment.cpp)
  add_library(uwb::bridge_config ALIAS uwb_bridge_config)
  target_link_libraries(uwb_bridge_config PUBLIC uwb_bridge_io uwb_config)
  uwb_bridge_warnings(uwb_bridge_config)
endif()
