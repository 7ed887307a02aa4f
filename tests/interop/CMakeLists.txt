# Interop with a second DDS stack: Cyclone DDS 0.10 (what rmw_cyclonedds_cpp runs on) talks to our
# Fast DDS writers and readers with ROS 2's topic names, type names and QoS.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(FATAL_ERROR "tests/interop needs Cyclone DDS 0.10 (Debian: cyclonedds-dev cyclonedds-tools); "
                      "configure with -DUWB_BUILD_TESTS=OFF to build without the tests")
endif()

# Every message type the test exchanges, and every type those include (idlc generates only the
# file it is given, never its includes).
set(interop_types
  builtin_interfaces/Time
  std_msgs/Header
  geometry_msgs/Point
  geometry_msgs/Quaternion
  geometry_msgs/Pose
  geometry_msgs/PoseWithCovariance
  geometry_msgs/PoseWithCovarianceStamped
  uwb_msgs/Range
  uwb_msgs/RangeArray
  uwb_msgs/CalibrationCommand
  uwb_msgs/CalibrationStatus
  uwb_msgs/Anchor
  uwb_msgs/AnchorMap
  uwb_msgs/TagFix
  diagnostic_msgs/KeyValue
  diagnostic_msgs/DiagnosticStatus
  diagnostic_msgs/DiagnosticArray
  builtin_interfaces/Duration
  std_msgs/ColorRGBA
  geometry_msgs/Vector3
  geometry_msgs/Transform
  geometry_msgs/TransformStamped
  tf2_msgs/TFMessage
  sensor_msgs/CompressedImage
  visualization_msgs/UVCoordinate
  visualization_msgs/MeshFile
  visualization_msgs/Marker
  visualization_msgs/MarkerArray)

# Our IDL (the files rosidl reads) -> the Cyclone variant (module dds_, T -> T_), at build time.
set(idl_roots ${PROJECT_SOURCE_DIR}/idl ${PROJECT_SOURCE_DIR}/idl/ros2)
set(cyclone_idl_root ${CMAKE_CURRENT_BINARY_DIR}/cyclone_idl)
set(cyclone_prefix cyclone)
set(source_idls)
set(cyclone_idls)
foreach(type ${interop_types})
  string(REPLACE "/" "/msg/" rel ${type})
  if(EXISTS ${PROJECT_SOURCE_DIR}/idl/${rel}.idl)
    list(APPEND source_idls ${PROJECT_SOURCE_DIR}/idl/${rel}.idl)
  else()
    list(APPEND source_idls ${PROJECT_SOURCE_DIR}/idl/ros2/${rel}.idl)
  endif()
  list(APPEND cyclone_idls ${cyclone_idl_root}/${cyclone_prefix}/${rel}.idl)
endforeach()
set(converter ${CMAKE_CURRENT_SOURCE_DIR}/to_cyclone_idl.cmake)
add_custom_command(
  OUTPUT ${cyclone_idls}
  COMMAND ${CMAKE_COMMAND} "-DSRC_ROOTS=${idl_roots}" -DOUT_ROOT=${cyclone_idl_root}
          -DPREFIX=${cyclone_prefix} "-DTYPES=${interop_types}" -P ${converter}
  DEPENDS ${source_idls} ${converter}
  COMMENT "Cyclone DDS variant of the message IDL"
  VERBATIM)

# idlc -> C type support; headers land in <bin>/cyclone/<pkg>/msg/<T>.h, apart from fastddsgen's.
# Final, as rosidl's types are: Cyclone writes XCDR2 for appendable types, which Fast CDR 1 cannot read.
idlc_generate(TARGET uwb_interop_cyclone_idl FILES ${cyclone_idls} BASE_DIR ${cyclone_idl_root}
              INCLUDES ${cyclone_idl_root} DEFAULT_EXTENSIBILITY final)
add_library(uwb_interop_cyclone_types STATIC)
# PRIVATE: the generated C is compiled here, as C, without our warning flags (it is not ours).
target_link_libraries(uwb_interop_cyclone_types PRIVATE uwb_interop_cyclone_idl)
target_link_libraries(uwb_interop_cyclone_types PUBLIC CycloneDDS::ddsc)
target_include_directories(uwb_interop_cyclone_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(uwb_interop_cyclone_types PRIVATE -w)

# What the three test executables share, compiled once.
add_library(uwb_interop_support STATIC cyclone_participant.cpp to_cyclone.cpp ros2_cyclone_node.cpp)
target_link_libraries(uwb_interop_support PUBLIC uwb_dds uwb_interop_cyclone_types)
uwb_warnings(uwb_interop_support)

add_executable(uwb_interop_test
  fast_loopback_participant.cpp
  message_samples.cpp
  leaves.cpp
  flatten_fast.cpp
  flatten_cyclone.cpp
  interop_test.cpp)
target_link_libraries(uwb_interop_test PRIVATE uwb_interop_support GTest::gtest_main)
uwb_warnings(uwb_interop_test)

# One process per test case (each on its own DDS domain, so ctest -j runs them side by side).
gtest_discover_tests(uwb_interop_test
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS interop TIMEOUT 30)

# ROS 2 clients on Cyclone DDS against the real uwb_calibrator and uwb_localizer processes
# (tests/support starts them from build/bin): a calibration driven over the wire, late latched and
# volatile map readers, fixes and poses at ROS 2 readers, /tf at a tf2 listener and the markers at a
# late RViz, and which ROS 2 QoS presets match.
if(TARGET uwb_calibrator AND TARGET uwb_localizer)
  add_executable(uwb_ros2_client_test ros2_deployment.cpp ros2_client_test.cpp)
  target_link_libraries(uwb_ros2_client_test PRIVATE uwb_interop_support uwb_viz uwb_test_support GTest::gtest_main)
  uwb_warnings(uwb_ros2_client_test)
  add_dependencies(uwb_ros2_client_test uwb_calibrator uwb_localizer)
  # Domains 54..56 and 58 (tests/support/domains.hpp), one per test: ctest -j runs them side by side.
  gtest_discover_tests(uwb_ros2_client_test
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS interop TIMEOUT 60)
endif()

# /diagnostics as rqt_robot_monitor reads it, from the real uwb_sim, uwb_bridge, uwb_calibrator and
# uwb_localizer; a device unplugged through uwb_sim's control FIFO.
if(TARGET uwb_calibrator AND TARGET uwb_localizer AND TARGET uwb_bridge AND TARGET uwb_sim)
  add_executable(uwb_ros2_diagnostics_test ros2_diagnostics_test.cpp)
  target_link_libraries(uwb_ros2_diagnostics_test PRIVATE uwb_interop_support uwb_test_support GTest::gtest_main)
  uwb_warnings(uwb_ros2_diagnostics_test)
  add_dependencies(uwb_ros2_diagnostics_test uwb_calibrator uwb_localizer uwb_bridge uwb_sim)
  gtest_discover_tests(uwb_ros2_diagnostics_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS interop TIMEOUT 60)
endif()
# Not in a unity batch: file-local helpers named like the other Cyclone files' (cyclone_error).
set_source_files_properties(ros2_cyclone_node.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
