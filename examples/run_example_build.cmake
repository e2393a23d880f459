# ctest driver of example.find_package: configures examples/find_package against an install
# prefix in a fresh WORK_DIR, builds it and runs the program.
#   cmake -DSOURCE=<dir> -DWORK_DIR=<dir> -DPREFIX=<prefix> -DGENERATOR=<g> -DC_COMPILER=<cc>
#         [-DCONFIG=<cfg>] -P run_example_build.cmake
cmake_minimum_required(VERSION 3.19)
file(REMOVE_RECURSE ${WORK_DIR})
set(config_args "")
if(CONFIG)
  set(config_args -DCMAKE_BUILD_TYPE=${CONFIG})
endif()
foreach(step configure build run)
  if(step STREQUAL "configure")
    set(command ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK_DIR} -G ${GENERATOR}
        -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_PREFIX_PATH=${PREFIX} ${config_args})
  elseif(step STREQUAL "build")
    set(command ${CMAKE_COMMAND} --build ${WORK_DIR})
  else()
    set(command ${WORK_DIR}/auvmpc_example)
  endif()
  execute_process(COMMAND ${command} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "example.find_package: ${step} failed (${rc})")
  endif()
endforeach()
