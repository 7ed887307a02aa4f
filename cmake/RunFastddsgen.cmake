# cmake -DFASTDDSGEN=... -DOUT_DIR=... -DWORK_DIR=... -DINCLUDES="a;b" -DIDLS="x.idl;y.idl" -P RunFastddsgen.cmake
# fastddsgen also generates every included IDL, flat into its output folder. Generate into a scratch
# folder and keep only the files of the IDLs asked for, so each package's folder holds its own types.
file(REMOVE_RECURSE ${WORK_DIR})
# -t: fastddsgen's preprocessed copies go here, not to /tmp/<Name>.idl.cc, which concurrent builds
# in other build folders would overwrite under each other.
file(MAKE_DIRECTORY ${WORK_DIR} ${WORK_DIR}/.fastddsgen-tmp ${OUT_DIR})
set(inc_args)
foreach(inc ${INCLUDES})
  list(APPEND inc_args -I ${inc})
endforeach()
execute_process(
  COMMAND ${FASTDDSGEN} -typeros2 -cs -replace -t ${WORK_DIR}/.fastddsgen-tmp ${inc_args} -d ${WORK_DIR} ${IDLS}
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fastddsgen failed (${rc}):\n${out}\n${err}")
endif()
foreach(idl ${IDLS})
  get_filename_component(name ${idl} NAME_WE)
  foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
    if(NOT EXISTS ${WORK_DIR}/${name}${suffix})
      message(FATAL_ERROR "fastddsgen did not write ${name}${suffix}:\n${out}\n${err}")
    endif()
    file(COPY_FILE ${WORK_DIR}/${name}${suffix} ${OUT_DIR}/${name}${suffix} ONLY_IF_DIFFERENT)
  endforeach()
endforeach()
