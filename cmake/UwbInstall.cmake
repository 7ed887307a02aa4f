# `cmake --install build`: libraries, headers (ours and the generated type support), IDL files,
# QoS profiles and executables, with the exported CMake package uwb_autocal:
#   find_package(uwb_autocal) -> uwb_autocal::msgs, ::calibrator, ::localizer, ::bridge (the DDS
#   participants' node classes), ::calibration, ::localization, ::bridge_io (the DDS-free
#   algorithm libraries), ::dds, ::config, ::app, ::viz (maps and fixes as /tf and RViz markers).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# target -> exported name
set(_uwb_exports
  uwb_config_vocabulary:config_vocabulary uwb_config:config uwb_app:app uwb_msgs:msgs uwb_dds:dds
  uwb_calibration:calibration uwb_localization:localization uwb_bridge_io:bridge_io
  uwb_bridge_config:bridge_config uwb_sim_world:sim_world uwb_propagation:propagation uwb_viz:viz
  uwb_calibrator_node:calibrator uwb_localizer_node:localizer uwb_bridge_node:bridge)
set(_uwb_targets)
foreach(pair ${_uwb_exports})
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 target)
  list(GET pair 1 name)
  if(TARGET ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
    list(APPEND _uwb_targets ${target})
  endif()
endforeach()

install(TARGETS ${_uwb_targets} EXPORT uwb_autocalTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Public headers of every library folder.
foreach(dir config app dds viz calibrator localizer bridge sim propagation
            calibrator/node localizer/node bridge/node)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/include)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
if(UWB_WITH_DDS)
  install(DIRECTORY ${CMAKE_BINARY_DIR}/idl/gen/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/uwb_autocal/idl
          FILES_MATCHING PATTERN "*.idl" PATTERN "*.xml" PATTERN "CMakeLists.txt")
endif()
install(FILES ${PROJECT_SOURCE_DIR}/qos/uwb_profiles.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/uwb_autocal/qos)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/demo.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/uwb_autocal/deploy OPTIONAL)

foreach(exe uwb_bridge uwb_calibrator uwb_localizer uwb_sim uwb_launch uwb_ctl)
  if(TARGET ${exe})
    install(TARGETS ${exe} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

set(UWB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/uwb_autocal)
install(EXPORT uwb_autocalTargets NAMESPACE uwb_autocal:: DESTINATION ${UWB_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/uwb_autocalConfig.cmake.in
  ${CMAKE_BINARY_DIR}/uwb_autocalConfig.cmake INSTALL_DESTINATION ${UWB_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/uwb_autocalConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/uwb_autocalConfig.cmake ${CMAKE_BINARY_DIR}/uwb_autocalConfigVersion.cmake
  DESTINATION ${UWB_CMAKE_DIR})
