# A build with nothing changed must do nothing (issue #19): make -n lists no compile, link or
# code generation step once `make test` has built everything. Only the Makefile generators are
# asked (-n is theirs); a rule that always re-runs (fastddsgen once did) fails it.
if(CMAKE_GENERATOR MATCHES "Makefiles")
  add_test(NAME build_tree_second_build_does_nothing
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/second_build_does_nothing.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(build_tree_second_build_does_nothing PROPERTIES LABELS build TIMEOUT 120)
endif()
