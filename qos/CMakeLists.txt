# The Fast DDS XML QoS profiles (compiled into uwb_dds, see dds/CMakeLists.txt).
# The profiles file ships next to the binaries, so participants find it without the source tree.
configure_file(uwb_profiles.xml ${CMAKE_BINARY_DIR}/share/uwb_autocal/uwb_profiles.xml COPYONLY)
set(UWB_DEFAULT_PROFILES_BUILD ${CMAKE_BINARY_DIR}/share/uwb_autocal/uwb_profiles.xml CACHE INTERNAL "")
