# ctest driver of build.arm_toolchain (registered by tests/CMakeLists.txt): configures the
# top-level project in a fresh WORK_DIR with the bundled Arm toolchain file and default options,
# as docs/EMBEDDED.md, "On a Cortex-M4F", says (plus CMAKE_EXPORT_COMPILE_COMMANDS for the -fPIC check),
# builds it, and checks the result:
#   - the firmware library libauvmpc_float.a was built (float is the cross build's default);
#   - the host-only parts were off by themselves (no Python libraries, tests, benchmarks or
#     simulator in the cache or the tree);
#   - no object of the library was compiled with -fPIC (compile_commands.json).
#
#   cmake -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... [-DMAKE_PROGRAM=...] [-DARM_PREFIX=...]
#         -P run_cross_build_test.cmake
cmake_minimum_required(VERSION 3.19)

include(${CMAKE_CURRENT_LIST_DIR}/auvmpc_run_step.cmake)

foreach(required SOURCE_DIR WORK_DIR GENERATOR)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "run_cross_build_test.cmake: ${required} is not set")
  endif()
endforeach()

set(args -S ${SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
    -DCMAKE_TOOLCHAIN_FILE=${SOURCE_DIR}/cmake/toolchain-arm-none-eabi.cmake
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
if(MAKE_PROGRAM)
  list(APPEND args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
if(ARM_PREFIX)
  list(APPEND args -DAUVMPC_ARM_TOOLCHAIN_PREFIX=${ARM_PREFIX})
endif()

file(REMOVE_RECURSE ${WORK_DIR})
run_step("configure with the Arm toolchain file" ${CMAKE_COMMAND} ${args})
run_step("build" ${CMAKE_COMMAND} --build ${WORK_DIR} --parallel 2)

if(NOT EXISTS ${WORK_DIR}/libauvmpc_float.a)
  message(FATAL_ERROR "no firmware library ${WORK_DIR}/libauvmpc_float.a")
endif()

file(STRINGS ${WORK_DIR}/CMakeCache.txt cache REGEX "^AUVMPC_[A-Z_]+:[A-Z]+=")
foreach(expected "AUVMPC_REAL:STRING=float" "AUVMPC_BUILD_PYTHON:BOOL=OFF"
                 "AUVMPC_BUILD_TESTS:BOOL=OFF" "AUVMPC_BUILD_BENCH:BOOL=OFF"
                 "AUVMPC_ALL_REAL_TYPES:BOOL=OFF")
  if(NOT expected IN_LIST cache)
    message(FATAL_ERROR "the cross build's cache has not ${expected}:\n${cache}")
  endif()
endforeach()
file(GLOB_RECURSE host_only ${WORK_DIR}/*auvmpc_py_* ${WORK_DIR}/*libauvmpc_sim*
     ${WORK_DIR}/*libauvmpc_double* ${WORK_DIR}/CTestTestfile.cmake)
if(host_only)
  message(FATAL_ERROR "host-only parts in the cross build: ${host_only}")
endif()

file(READ ${WORK_DIR}/compile_commands.json commands)
string(FIND "${commands}" "-fPIC" pic)
if(NOT pic EQUAL -1)
  message(FATAL_ERROR "objects of the cross build are compiled with -fPIC "
                      "(${WORK_DIR}/compile_commands.json)")
endif()
message(STATUS "cross build with the Arm toolchain file: ${WORK_DIR}/libauvmpc_float.a, "
               "host-only parts off, no -fPIC")
