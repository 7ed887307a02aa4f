# What every executable shares: command line, logging, signals, deployment loading.
add_library(uwb_app STATIC src/cli.cpp)
add_library(uwb::app ALIAS uwb_app)
target_include_directories(uwb_app PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(uwb_app PUBLIC uwb_config CLI11::CLI11 spdlog::spdlog Threads::Threads)
uwb_warnings(uwb_app)
