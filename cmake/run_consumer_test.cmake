# ctest driver of the consumer tests (registered by cmake/auvmpc_install.cmake): one step of
# building tests/consumer against auvmpc, run as `cmake -D... -P run_consumer_test.cmake`.
#
# MODE=install           cmake --install BINARY_DIR into a fresh PREFIX, then check its files
#                        (build_config.h records REAL and N_MAX, the stand-in is not there).
# MODE=install_build     configure SOURCE_DIR in WORK_DIR as a firmware team would (the README's
#                        recipe: AUVMPC_REAL=REAL, AUVMPC_N_MAX=N_MAX, tests, Python and
#                        benchmarks off), build it, install it into a fresh PREFIX and check
#                        that as MODE=install does: the installed library of the other real type.
# MODE=add_subdirectory  configure, build and run the consumer with add_subdirectory(SOURCE_DIR),
#                        auvmpc built with AUVMPC_REAL=REAL.
# MODE=find_package      the same with find_package(auvmpc VERSION CONFIG) from PREFIX; checks
#                        that the package was found there and not elsewhere.
# MODE=mismatch          find_package from PREFIX, the consumer compiled with
#                        -DAUVMPC_N_MAX=CONFLICTING_N_MAX: the build must fail, on the #error of
#                        auvmpc/build_config.h (any other failure fails the test).
# N_MAX: the AUVMPC_N_MAX the consumer must see (install: the one build_config.h records;
# add_subdirectory: also passed to the auvmpc configure as -DAUVMPC_N_MAX).
# Common: CONSUMER_SOURCE_DIR, WORK_DIR (emptied first), GENERATOR, C_COMPILER, CONFIG (may be
# empty), WITH_SIM (ON: the consumer also requires and links auvmpc::sim).
cmake_minimum_required(VERSION 3.19)

include(${CMAKE_CURRENT_LIST_DIR}/auvmpc_run_step.cmake)

if(NOT DEFINED MODE)
  message(FATAL_ERROR "run_consumer_test.cmake: MODE is not set")
endif()
set(config_args "")
if(CONFIG)
  set(config_args --config ${CONFIG})
endif()

if(MODE STREQUAL "install_build")
  file(REMOVE_RECURSE ${WORK_DIR})
  set(build_type_args "")
  if(CONFIG)
    set(build_type_args -DCMAKE_BUILD_TYPE=${CONFIG})
  endif()
  run_step("configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
           -DCMAKE_C_COMPILER=${C_COMPILER} ${build_type_args} -DAUVMPC_REAL=${REAL}
           -DAUVMPC_N_MAX=${N_MAX} -DAUVMPC_ALL_REAL_TYPES=OFF -DAUVMPC_BUILD_TESTS=OFF
           -DAUVMPC_BUILD_PYTHON=OFF -DAUVMPC_BUILD_BENCH=OFF)
  run_step("build" ${CMAKE_COMMAND} --build ${WORK_DIR} --parallel 2 ${config_args})
  set(BINARY_DIR ${WORK_DIR})
  set(MODE install)
endif()

if(MODE STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  run_step("install" ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${PREFIX} ${config_args})
  foreach(pattern include/auvmpc/auvmpc.h include/auvmpc/config.h
                  include/auvmpc/c_auv4_surrogate.h include/auvmpc/build_config.h
                  lib*/cmake/auvmpc/auvmpcConfig.cmake
                  lib*/cmake/auvmpc/auvmpcConfigVersion.cmake
                  lib*/cmake/auvmpc/auvmpcTargets.cmake)
    file(GLOB found ${PREFIX}/${pattern})
    if(NOT found)
      message(FATAL_ERROR "the install into ${PREFIX} has no ${pattern}")
    endif()
  endforeach()
  # The package carries the sizes the library was built with.
  file(STRINGS ${PREFIX}/include/auvmpc/build_config.h recorded
       REGEX "^#define AUVMPC_BUILD_N_MAX ")
  if(NOT recorded STREQUAL "#define AUVMPC_BUILD_N_MAX ${N_MAX}")
    message(FATAL_ERROR "installed build_config.h records '${recorded}', expected N_MAX ${N_MAX}")
  endif()
  # ... and its real type, in the one build_config.h there is (never the source tree's stand-in).
  if(REAL STREQUAL "float")
    set(flag 1)
  else()
    set(flag 0)
  endif()
  file(STRINGS ${PREFIX}/include/auvmpc/build_config.h recorded_real
       REGEX "^#define AUVMPC_BUILD_(USE_FLOAT|CONFIG_GENERATED) ")
  if(NOT recorded_real STREQUAL "#define AUVMPC_BUILD_CONFIG_GENERATED 1;#define AUVMPC_BUILD_USE_FLOAT ${flag}")
    message(FATAL_ERROR "installed build_config.h records '${recorded_real}', expected the "
                        "generated header of the ${REAL} library (AUVMPC_BUILD_USE_FLOAT ${flag})")
  endif()
  message(STATUS "installed into ${PREFIX} (${recorded}; ${recorded_real})")
  return()
endif()

if(NOT MODE MATCHES "^(add_subdirectory|find_package|mismatch)$")
  message(FATAL_ERROR "run_consumer_test.cmake: unknown MODE '${MODE}'")
endif()

set(configure_args
  -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
  -DCMAKE_C_COMPILER=${C_COMPILER}
  -DCONSUMER_EXPECTED_REAL=${REAL}
  -DCONSUMER_EXPECTED_N_MAX=${N_MAX}
  -DCONSUMER_WITH_SIM=${WITH_SIM})
if(CONFIG)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${CONFIG})
endif()
if(MODE STREQUAL "add_subdirectory")
  list(APPEND configure_args -DCONSUMER_USE_FIND_PACKAGE=OFF -DAUVMPC_SOURCE_DIR=${SOURCE_DIR}
       -DAUVMPC_REAL=${REAL} -DAUVMPC_N_MAX=${N_MAX})
else()
  list(APPEND configure_args -DCONSUMER_USE_FIND_PACKAGE=ON -DCMAKE_PREFIX_PATH=${PREFIX}
       -DCONSUMER_AUVMPC_VERSION=${VERSION})
endif()
if(MODE STREQUAL "mismatch")
  list(APPEND configure_args -DCONSUMER_CONFLICTING_N_MAX=${CONFLICTING_N_MAX})
endif()

file(REMOVE_RECURSE ${WORK_DIR})
run_step("configure" ${CMAKE_COMMAND} ${configure_args})

if(MODE STREQUAL "mismatch")
  # The build must fail, and for the right reason: the #error of build_config.h.
  message(STATUS "build with -DAUVMPC_N_MAX=${CONFLICTING_N_MAX} (must be refused)")
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR} ${config_args}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(rc EQUAL 0)
    message(FATAL_ERROR "the consumer built with a conflicting -DAUVMPC_N_MAX=${CONFLICTING_N_MAX}")
  endif()
  if(NOT "${out}${err}" MATCHES "AUVMPC_N_MAX differs from the ${N_MAX} the library was built with")
    message(FATAL_ERROR "the build failed, but not on the #error of auvmpc/build_config.h")
  endif()
  message(STATUS "consumer with -DAUVMPC_N_MAX=${CONFLICTING_N_MAX}: refused at compile time")
  return()
endif()
run_step("build" ${CMAKE_COMMAND} --build ${WORK_DIR} --parallel 2 ${config_args})

if(MODE STREQUAL "find_package")
  # The package must come from the fresh install, not from a stray copy on the machine.
  file(STRINGS ${WORK_DIR}/CMakeCache.txt dir_line REGEX "^auvmpc_DIR:")
  string(REGEX REPLACE "^[^=]*=" "" auvmpc_dir "${dir_line}")
  file(REAL_PATH "${auvmpc_dir}" auvmpc_dir)
  file(REAL_PATH "${PREFIX}" prefix_real)
  string(FIND "${auvmpc_dir}/" "${prefix_real}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "auvmpc was found in '${auvmpc_dir}', not under ${PREFIX}")
  endif()
  message(STATUS "auvmpc package found in ${auvmpc_dir}")
endif()

set(exe "")
foreach(candidate ${WORK_DIR}/${CONFIG}/auvmpc_consumer ${WORK_DIR}/${CONFIG}/auvmpc_consumer.exe
                  ${WORK_DIR}/auvmpc_consumer ${WORK_DIR}/auvmpc_consumer.exe)
  if(NOT exe AND EXISTS ${candidate} AND NOT IS_DIRECTORY ${candidate})
    set(exe ${candidate})
  endif()
endforeach()
if(NOT exe)
  message(FATAL_ERROR "no auvmpc_consumer executable under ${WORK_DIR}")
endif()
execute_process(COMMAND ${exe} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${exe} failed (${rc})")
endif()
if(NOT out MATCHES "real type: ${REAL}\n")
  message(FATAL_ERROR "${exe} did not report the real type ${REAL}")
endif()
if(NOT out MATCHES "sizes: N_MAX ${N_MAX} ")
  message(FATAL_ERROR "${exe} did not report AUVMPC_N_MAX ${N_MAX}")
endif()
message(STATUS "consumer via ${MODE} (${REAL}): ok")
