# cmake -DSRC_ROOTS="dirA;dirB" -DOUT_ROOT=dir -DPREFIX=cyclone -DTYPES="pkg/T;pkg/U" -P to_cyclone_idl.cmake
#
# Writes the Cyclone DDS variant of rosidl IDL files, which is what rmw_cyclonedds puts on the wire:
# Cyclone's idlc takes the wire type name from the IDL scope, so every `struct T` of `pkg::msg`
# becomes `module dds_ { struct T_ }` (type name pkg::msg::dds_::T_) and every reference to
# `pkg::msg::U` becomes `pkg::msg::dds_::U_`. Each input pkg/msg/T.idl (found in the first of
# SRC_ROOTS that has it) is written to OUT_ROOT/PREFIX/pkg/msg/T.idl, with includes pointing into
# PREFIX/ (so the generated C headers never shadow fastddsgen's pkg/msg/T.h) and an include guard
# (rosidl IDL has none, and RangeArray reaches Time twice). @verbatim comments and @default values
# are dropped: idlc's C generator ignores both and only warns. Constants modules are kept.

cmake_minimum_required(VERSION 3.22)

foreach(var SRC_ROOTS OUT_ROOT PREFIX TYPES)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "to_cyclone_idl.cmake: -D${var}=... is required")
  endif()
endforeach()

# An annotation's argument list, with double-quoted strings (which may hold parentheses).
set(annotation_args "\\(([^()\"]|\"([^\"\\\\]|\\\\.)*\")*\\)")

function(convert_one type_path)
  if(NOT type_path MATCHES "^([A-Za-z0-9_]+)/([A-Za-z0-9_]+)$")
    message(FATAL_ERROR "to_cyclone_idl.cmake: '${type_path}' is not of the form pkg/Type")
  endif()
  set(pkg ${CMAKE_MATCH_1})
  set(name ${CMAKE_MATCH_2})
  set(src "")
  foreach(root ${SRC_ROOTS})
    if(src STREQUAL "" AND EXISTS ${root}/${pkg}/msg/${name}.idl)
      set(src ${root}/${pkg}/msg/${name}.idl)
    endif()
  endforeach()
  if(src STREQUAL "")
    message(FATAL_ERROR "to_cyclone_idl.cmake: ${pkg}/msg/${name}.idl is in none of: ${SRC_ROOTS}")
  endif()
  file(READ ${src} body)

  # Comments and defaults that idlc's C back end would ignore.
  string(REGEX REPLACE "@(verbatim|default)[ \t\r\n]*${annotation_args}" "" body "${body}")
  # Includes of other message files move under PREFIX/.
  string(REGEX REPLACE "#include \"([A-Za-z0-9_]+/msg/[A-Za-z0-9_]+\\.idl)\""
         "#include \"${PREFIX}/\\1\"" body "${body}")
  # References to message types: pkg::msg::U -> pkg::msg::dds_::U_ (constants modules are
  # never referenced by a member, so nothing else has this shape).
  string(REGEX REPLACE "([A-Za-z0-9_]+)::msg::([A-Za-z0-9_]+)" "\\1::msg::dds_::\\2_" body "${body}")

  # Every struct T { ... }; becomes module dds_ { struct T_ { ... }; }; (rosidl never nests structs,
  # so a struct ends at the first "};" after its opening brace).
  set(out "")
  set(structs 0)
  while(TRUE)
    string(REGEX MATCH "struct[ \t\r\n]+([A-Za-z0-9_]+)[ \t\r\n]*{" opening "${body}")
    if(opening STREQUAL "")
      break()
    endif()
    set(struct_name ${CMAKE_MATCH_1})
    string(FIND "${body}" "${opening}" start)
    string(LENGTH "${opening}" opening_len)
    math(EXPR members_start "${start} + ${opening_len}")
    string(SUBSTRING "${body}" 0 ${start} before)
    string(SUBSTRING "${body}" ${members_start} -1 rest)
    string(FIND "${rest}" "};" end)
    if(end LESS 0)
      message(FATAL_ERROR "to_cyclone_idl.cmake: ${src}: struct ${struct_name} has no closing '};'")
    endif()
    string(SUBSTRING "${rest}" 0 ${end} members)
    math(EXPR after_start "${end} + 2")
    string(SUBSTRING "${rest}" ${after_start} -1 body)
    string(APPEND out "${before}module dds_ {\nstruct ${struct_name}_ {${members}};\n};")
    math(EXPR structs "${structs} + 1")
  endwhile()
  string(APPEND out "${body}")
  if(structs EQUAL 0)
    message(FATAL_ERROR "to_cyclone_idl.cmake: ${src} defines no struct")
  endif()

  string(TOUPPER "UWB_INTEROP_CYCLONE_${pkg}_${name}_IDL" guard)
  set(dest ${OUT_ROOT}/${PREFIX}/${pkg}/msg/${name}.idl)
  file(WRITE ${dest}
       "// Generated from ${src} by to_cyclone_idl.cmake: do not edit.\n"
       "#ifndef ${guard}\n#define ${guard}\n${out}#endif\n")
endfunction()

foreach(type_path ${TYPES})
  convert_one(${type_path})
endforeach()
