# libFuzzer targets for the bridge's parsers and sessions and for the bag reader (UWB_BUILD_FUZZ=ON,
# clang only).
# Each target is built with -fsanitize=fuzzer,address,undefined over its own instrumented copy
# of the parser/session sources. Seed corpora live in fuzz/corpus/<name>/ (committed, read-only
# to the runs: new inputs go to a work directory in the build tree).
#   cmake --preset fuzz && cmake --build --preset fuzz --target uwb_fuzzers
#   build-fuzz/bin/fuzz_pans_shell -runs=1000000 build-fuzz/fuzz/work/pans_shell fuzz/corpus/pans_shell
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "UWB_BUILD_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

set(UWB_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

add_library(uwb_bridge_fuzz_objects STATIC ${UWB_BRIDGE_PARSER_SOURCES} ${UWB_BRIDGE_SESSION_SOURCES})
target_include_directories(uwb_bridge_fuzz_objects PUBLIC ${UWB_BRIDGE_INCLUDE_DIR})
target_link_libraries(uwb_bridge_fuzz_objects PUBLIC uwb_config_vocabulary)
target_compile_options(uwb_bridge_fuzz_objects PUBLIC -fsanitize=fuzzer-no-link ${UWB_FUZZ_SANITIZERS})
uwb_bridge_warnings(uwb_bridge_fuzz_objects)

add_custom_target(uwb_fuzzers)

function(uwb_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE uwb_bridge_fuzz_objects)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${UWB_FUZZ_SANITIZERS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${UWB_FUZZ_SANITIZERS})
  uwb_bridge_warnings(fuzz_${name})
  add_dependencies(uwb_fuzzers fuzz_${name})
  if(UWB_BUILD_TESTS)
    # A short smoke run as a ctest: 20000 executions from the committed seeds.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
    file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
    add_test(NAME fuzz_smoke_${name}
             COMMAND fuzz_${name} -runs=20000 -seed=1 -max_len=4096
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}-
                     ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_smoke_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endfunction()

uwb_fuzzer(tiers_autocal)
uwb_fuzzer(pans_shell)
uwb_fuzzer(pans_tlv)
uwb_fuzzer(sessions)

# The bag reader (uwb::bag, bag/) on damaged bags: its own instrumented copy, with sqlite3 and yaml-cpp.
if(TARGET uwb_bag)
  find_package(SQLite3 REQUIRED)
  add_library(uwb_bag_fuzz_objects STATIC ${UWB_BAG_SOURCES})
  # One unit per file, as bag/ builds them (their file-local helpers clash in a unity batch).
  set_target_properties(uwb_bag_fuzz_objects PROPERTIES UNITY_BUILD OFF)
  target_include_directories(uwb_bag_fuzz_objects PUBLIC ${UWB_BAG_INCLUDE_DIR})
  target_link_libraries(uwb_bag_fuzz_objects PUBLIC yaml-cpp SQLite::SQLite3)
  target_compile_options(uwb_bag_fuzz_objects PUBLIC -fsanitize=fuzzer-no-link ${UWB_FUZZ_SANITIZERS})
  uwb_bridge_warnings(uwb_bag_fuzz_objects)
  uwb_fuzzer(bag_reader)
  target_link_libraries(fuzz_bag_reader PRIVATE uwb_bag_fuzz_objects)
endif()
