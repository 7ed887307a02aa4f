# uwb_warnings(<target>): strict warnings for our own code; errors when UWB_WERROR is on.
function(uwb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
  if(UWB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
