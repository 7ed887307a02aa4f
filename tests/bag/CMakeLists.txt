# uwb::bag alone (no DDS): writer and reader, metadata.yaml and QoS text, damaged bags, the real
# ROS 2 bag of tests/data/real. With DDS: messages through bags as CDR (and the real bag's Range
# and PoseStamped decoded), and uwb_ctl record / play / recalibrate as real processes.
find_package(SQLite3 REQUIRED)

add_executable(bag_tests
  bag_roundtrip_test.cpp
  bag_metadata_test.cpp
  bag_damage_test.cpp
  tiers_bag_test.cpp)
target_compile_definitions(bag_tests PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
target_link_libraries(bag_tests PRIVATE uwb_bag uwb_test_support SQLite::SQLite3 GTest::gtest_main)
uwb_warnings(bag_tests)
gtest_discover_tests(bag_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bag)

if(UWB_WITH_DDS)
  add_executable(bag_message_tests bag_messages_test.cpp)
  target_compile_definitions(bag_message_tests PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
  target_link_libraries(bag_message_tests PRIVATE uwb_bag uwb_dds uwb_test_support GTest::gtest_main)
  uwb_warnings(bag_message_tests)
  gtest_discover_tests(bag_message_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bag)
endif()

# uwb_ctl record / play / recalibrate as real processes (play and recalibrate refuse damaged bags
# before DDS; the record -> play test runs the simulated deployment over loopback DDS).
if(UWB_WITH_DDS AND TARGET uwb_ctl AND TARGET uwb_calibrator_node)
  add_executable(test_bag_ctl ctl_bag_test.cpp)
  target_compile_definitions(test_bag_ctl PRIVATE UWB_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real")
  target_link_libraries(test_bag_ctl PRIVATE uwb_bag uwb_calibrator_node uwb_test_support GTest::gtest_main)
  uwb_warnings(test_bag_ctl)
  gtest_discover_tests(test_bag_ctl DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120)
  add_dependencies(test_bag_ctl uwb_ctl)
endif()
if(UWB_WITH_DDS AND TARGET uwb_ctl AND TARGET uwb_launch AND TARGET uwb_sim AND TARGET uwb_bridge
   AND TARGET uwb_calibrator AND TARGET uwb_localizer)
  add_executable(test_bag_record_play record_play_test.cpp)
  target_link_libraries(test_bag_record_play PRIVATE uwb_bag uwb_dds uwb_test_support GTest::gtest_main)
  uwb_warnings(test_bag_record_play)
  gtest_discover_tests(test_bag_record_play DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 180)
  add_dependencies(test_bag_record_play uwb_ctl uwb_launch uwb_sim uwb_bridge uwb_calibrator uwb_localizer)
endif()
# Not in a unity batch: its file-local kTiers is bag_metadata_test.cpp's too.
set_source_files_properties(tiers_bag_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
