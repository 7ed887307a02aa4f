# uwb::bag: rosbag2 bags in their sqlite3 storage (DDS-free): metadata.yaml (yaml-cpp), the
# topics and messages tables (libsqlite3), the offered QoS profiles. uwb_ctl record, play and
# recalibrate are thin shells over it.
find_package(SQLite3 REQUIRED)

# Listed apart so fuzz/ can build them instrumented.
set(UWB_BAG_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/bag_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/bag_writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/db_file_check.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/metadata.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/qos_profile.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sqlite_db.cpp
  CACHE INTERNAL "bag library sources")
set(UWB_BAG_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include CACHE INTERNAL "bag library headers")

add_library(uwb_bag STATIC ${UWB_BAG_SOURCES})
add_library(uwb::bag ALIAS uwb_bag)
target_include_directories(uwb_bag
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(uwb_bag PUBLIC yaml-cpp PRIVATE SQLite::SQLite3)
target_compile_features(uwb_bag PUBLIC cxx_std_17)
uwb_warnings(uwb_bag)
# Not in a unity batch: both define the same file-local helpers, and the reader's Impl holds a
# file-local type (GCC's -Wsubobject-linkage counts an included .cpp as a header).
set_source_files_properties(src/bag_reader.cpp src/bag_writer.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
