# Install into a temporary prefix, build examples/embed_localizer with find_package(uwb_autocal),
# and run it against a simulated deployment.
if(TARGET uwb_localizer_node AND TARGET uwb_sim AND TARGET uwb_bridge AND TARGET uwb_calibrator)
  add_test(NAME install_find_package_example
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} 151
                   "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
  set_tests_properties(install_find_package_example PROPERTIES LABELS "install;slow" TIMEOUT 400)
endif()
