# uwb_warnings(<target>): strict warnings for our own code; errors when UWB_WERROR is on.
function(uwb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor
                         $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)
  if(UWB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
