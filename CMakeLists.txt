cmake_minimum_required(VERSION 3.22)
project(uwb_autocal VERSION 0.1.0 LANGUAGES C CXX)

# uwb-autocal: autocalibrating UWB anchor networks on Fast DDS.
# DDS-free algorithm libraries (calibrator, localizer, bridge protocols, simulator world) build
# with UWB_WITH_DDS=OFF, so they can be developed, tested and benchmarked alone.

option(UWB_WITH_DDS "Build the DDS participants, IDL type support and integration tests" ON)
option(UWB_BUILD_TESTS "Build the tests" ON)
option(UWB_BUILD_BENCH "Build the benchmarks" ON)
option(UWB_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(UWB_WERROR "Treat warnings as errors in our code" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithAsserts CACHE STRING "Build type" FORCE)
endif()
# Release optimisation with assert() kept: what `make demo` builds.
set(CMAKE_CXX_FLAGS_RELWITHASSERTS "-O2 -g1" CACHE STRING "" FORCE)
set(CMAKE_C_FLAGS_RELWITHASSERTS "-O2 -g1" CACHE STRING "" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_RELWITHASSERTS "" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_RELWITHASSERTS "" CACHE STRING "" FORCE)

# Unity builds: the sources of a target compiled a few at a time in one translation unit, so the
# heavy headers (Fast DDS, Eigen, Ceres, GoogleTest) are parsed once per batch instead of once per
# file. A file that cannot share a unit (static helpers of the same name) sets
# SKIP_UNITY_BUILD_INCLUSION. -DUWB_UNITY_BUILD=OFF for one unit per file (e.g. to check includes).
option(UWB_UNITY_BUILD "Compile each target's sources in batches (unity build)" ON)
set(CMAKE_UNITY_BUILD ${UWB_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(UwbWarnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
if(UWB_WITH_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
endif()
if(UWB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(UWB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Adds a folder when it exists, so components can land one at a time. UWB_SKIP lists folders
# (relative to their parent, e.g. "sim;tests/sim") to leave out of a development build.
set(UWB_SKIP "" CACHE STRING "Folders to leave out of this build")
macro(uwb_add_if_present dir)
  file(RELATIVE_PATH _uwb_rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT _uwb_rel IN_LIST UWB_SKIP)
    add_subdirectory(${dir})
  endif()
endmacro()

# DDS-free libraries
uwb_add_if_present(qos)            # Fast DDS XML QoS profiles
uwb_add_if_present(config)         # deployment file loader (yaml-cpp)
uwb_add_if_present(app)            # what every executable shares: CLI, logging, signals
uwb_add_if_present(calibrator)     # anchor self-calibration (Ceres)
uwb_add_if_present(localizer)      # tag multilateration
uwb_add_if_present(bridge)         # DWM1001 protocol parsers and serial I/O
uwb_add_if_present(sim)            # simulated world and DWM1001 emulator (uwb_sim)
uwb_add_if_present(propagation)    # odometry propagation of anchors between calibrations
uwb_add_if_present(study)          # the paper's evaluation, offline
uwb_add_if_present(bag)            # rosbag2 bags (sqlite3 storage): uwb_ctl record, play, recalibrate

if(UWB_WITH_DDS)
  uwb_add_if_present(idl)          # fastddsgen type support, ROS 2 names
  uwb_add_if_present(dds)          # thin RAII layer over Fast DDS shared by all participants
  uwb_add_if_present(viz)          # maps and fixes as /tf transforms and RViz markers (no DDS entities)
  uwb_add_if_present(calibrator/node)
  uwb_add_if_present(localizer/node)
  uwb_add_if_present(bridge/node)
  uwb_add_if_present(launch)       # uwb_launch supervisor
  uwb_add_if_present(ctl)          # uwb_ctl operator client
endif()

if(UWB_BUILD_TESTS)
  uwb_add_if_present(tests)
endif()
if(UWB_BUILD_BENCH)
  uwb_add_if_present(bench)
endif()
if(UWB_BUILD_FUZZ)
  uwb_add_if_present(fuzz)
endif()

# `make demo` builds this target: the executables and what they link, none of the tests,
# benchmarks, fuzzers or the interop vendor's types (`make test` builds everything).
add_custom_target(uwb_demo)
foreach(exe uwb_launch uwb_sim uwb_bridge uwb_calibrator uwb_localizer uwb_ctl)
  if(TARGET ${exe})
    add_dependencies(uwb_demo ${exe})
  endif()
endforeach()

include(UwbInstall)
