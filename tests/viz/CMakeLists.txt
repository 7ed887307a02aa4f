# uwb::viz: frame names, transforms, covariance ellipsoids, RViz markers, the rate limit (no DDS).
add_executable(viz_tests
  anchor_markers_test.cpp
  covariance_ellipsoid_test.cpp
  rate_limiter_test.cpp
  transforms_test.cpp)
target_link_libraries(viz_tests PRIVATE uwb_viz GTest::gtest_main)
uwb_warnings(viz_tests)
gtest_discover_tests(viz_tests DISCOVERY_TIMEOUT 60)
