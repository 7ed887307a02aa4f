# uwb_warnings(<target>): strict warnings for our own code; errors when UWB_WERROR is on.
# -Wmissing-declarations: a function with external linkage needs a declaration first (its header),
# so a helper meant for one file is static or in an anonymous namespace, and a header that drifted
# from its .cpp is caught at compile time rather than at link time in another target.
function(uwb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor -Wmissing-declarations
                         $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)
  if(UWB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
