# ctest driver of sanitize.c_tests (registered by cmake/auvmpc_robustness.cmake): configures a
# sub-build of auvmpc with AddressSanitizer + UndefinedBehaviorSanitizer, builds the libraries
# and the C tests, and runs every C test there (label "c": the unit tests, the whole missions of
# test_mission, test_faults, test_determinism, test_long_mission, the no-heap check and the
# fuzz regressions). Any sanitizer report aborts the test program (-fno-sanitize-recover=all).
#
#   cmake -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -DC_COMPILER=... [-DMAKE_PROGRAM=...]
#         [-DBUILD_TYPE=RelWithDebInfo] [-DREAL=double] [-DPARALLEL=2] [-DTESTS=regex]
#         -P run_sanitized_tests.cmake
# The work directory is kept between runs (incremental rebuilds); delete it to start afresh.
cmake_minimum_required(VERSION 3.19)

include(${CMAKE_CURRENT_LIST_DIR}/auvmpc_run_step.cmake)

foreach(required SOURCE_DIR WORK_DIR GENERATOR C_COMPILER)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "run_sanitized_tests.cmake: ${required} is not set")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE RelWithDebInfo)
endif()
if(NOT REAL)
  set(REAL double)
endif()
if(NOT PARALLEL)
  set(PARALLEL 2)
endif()

set(configure_args -S ${SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DAUVMPC_REAL=${REAL} -DAUVMPC_SANITIZE=ON
    -DAUVMPC_BUILD_PYTHON=OFF -DAUVMPC_BUILD_BENCH=OFF -DAUVMPC_INSTALL=OFF)
if(MAKE_PROGRAM)
  list(APPEND configure_args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()

run_step("configure (sanitized)" ${CMAKE_COMMAND} ${configure_args})
run_step("build (sanitized)" ${CMAKE_COMMAND} --build ${WORK_DIR} --parallel ${PARALLEL}
         --config ${BUILD_TYPE})

# Sanitizer reports go to stderr, which ctest shows for a failing test; abort on the first.
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
# The fast mode of the long survey (1 simulated hour instead of 10) under the sanitizers.
if(NOT DEFINED ENV{AUVMPC_LONG_MISSION_HOURS})
  set(ENV{AUVMPC_LONG_MISSION_HOURS} 1)
endif()
set(ctest_args --test-dir ${WORK_DIR} --output-on-failure -L "^c$" -j ${PARALLEL}
    -C ${BUILD_TYPE})
if(TESTS)
  list(APPEND ctest_args -R ${TESTS})
endif()
run_step("C tests (sanitized)" ${CMAKE_CTEST_COMMAND} ${ctest_args})
message(STATUS "every C test passed under -fsanitize=address,undefined")
