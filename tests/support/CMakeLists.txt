# Shared by integration tests: real processes, temporary folders, bounded waits.
add_library(uwb_test_support STATIC process.cpp)
target_include_directories(uwb_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uwb_test_support PUBLIC Threads::Threads)
uwb_warnings(uwb_test_support)
