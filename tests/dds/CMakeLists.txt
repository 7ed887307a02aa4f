add_executable(test_dds_layer dds_layer_test.cpp)
target_link_libraries(test_dds_layer PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
uwb_warnings(test_dds_layer)
gtest_discover_tests(test_dds_layer DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds)

add_executable(test_dds_env_profile env_profile_test.cpp)
target_link_libraries(test_dds_env_profile PRIVATE uwb_dds uwb_test_support GTest::gtest_main)
uwb_warnings(test_dds_env_profile)
gtest_discover_tests(test_dds_env_profile DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds
  ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${CMAKE_CURRENT_SOURCE_DIR}/env_profiles.xml")

# Localizer shards: the tag -> shard assignment and the /uwb/ranges content filter (no DDS traffic).
add_executable(test_tag_shards tag_shards_test.cpp)
target_link_libraries(test_tag_shards PRIVATE uwb_dds GTest::gtest_main)
uwb_warnings(test_tag_shards)
gtest_discover_tests(test_tag_shards DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds)

# The grouping of a /uwb/ranges sample into tag updates that the localizer and the calibrator share
# (message types only, no DDS traffic).
add_executable(test_tag_updates tag_updates_test.cpp)
target_link_libraries(test_tag_updates PRIVATE uwb_dds uwb_localization uwb_calibration GTest::gtest_main)
uwb_warnings(test_tag_updates)
gtest_discover_tests(test_tag_updates DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds)
