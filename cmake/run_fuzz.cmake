# ctest driver of the libFuzzer tests (registered by cmake/auvmpc_robustness.cmake).
#
# MODE=build  configures fuzz/ (its own CMake project, compiler CLANG) in WORK_DIR and builds
#             every harness, fuzz_<harness>_double and _float
#             (-fsanitize=fuzzer,address,undefined): api (fuzz/fuzz_api.c, the whole API from
#             one entry point) and those of fuzz/harnesses.cmake (one per entry point).
# MODE=run    runs WORK_DIR/fuzz_HARNESS_REAL (HARNESS default api) for SECONDS
#             (-max_total_time) on a working copy of fuzz/corpus/HARNESS plus
#             fuzz/regressions/HARNESS. New inputs stay in WORK_DIR/corpus-HARNESS-REAL; a
#             crashing input is written to WORK_DIR/artifacts-HARNESS-REAL/ and fails the test:
#             copy it to fuzz/regressions/HARNESS/ once the cause is fixed.
# Common: SOURCE_DIR, WORK_DIR, GENERATOR, MAKE_PROGRAM (may be empty).
cmake_minimum_required(VERSION 3.19)

include(${CMAKE_CURRENT_LIST_DIR}/auvmpc_run_step.cmake)

if(MODE STREQUAL "build")
  set(args -S ${SOURCE_DIR}/fuzz -B ${WORK_DIR} -G ${GENERATOR} -DCMAKE_C_COMPILER=${CLANG}
           -DCMAKE_BUILD_TYPE=RelWithDebInfo)
  if(MAKE_PROGRAM)
    list(APPEND args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
  endif()
  run_step("configure (clang, libFuzzer)" ${CMAKE_COMMAND} ${args})
  run_step("build" ${CMAKE_COMMAND} --build ${WORK_DIR} --parallel 2)
  return()
endif()

if(NOT MODE STREQUAL "run")
  message(FATAL_ERROR "run_fuzz.cmake: unknown MODE '${MODE}'")
endif()
if(NOT HARNESS)
  set(HARNESS api)
endif()
set(fuzzer ${WORK_DIR}/fuzz_${HARNESS}_${REAL})
if(NOT EXISTS ${fuzzer})
  message(FATAL_ERROR "no fuzzer ${fuzzer}: run the fuzz.build test first")
endif()
if(NOT SECONDS)
  set(SECONDS 60)
endif()
if(HARNESS STREQUAL "api")
  set(name ${REAL}) # the working directories' names from before the per-entry-point harnesses
else()
  set(name ${HARNESS}-${REAL})
endif()
set(corpus ${WORK_DIR}/corpus-${name})
set(artifacts ${WORK_DIR}/artifacts-${name})
file(MAKE_DIRECTORY ${corpus} ${artifacts})
set(inputs "")
foreach(dir ${SOURCE_DIR}/fuzz/corpus/${HARNESS} ${SOURCE_DIR}/fuzz/regressions/${HARNESS})
  if(IS_DIRECTORY ${dir})
    list(APPEND inputs ${dir})
  endif()
endforeach()
# -timeout: one input may take this long (the slowest legal settings run Newton 100 x 100);
# -rss_limit_mb: the harness allocates nothing, so growth would be a leak.
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
run_step("fuzz ${HARNESS} ${REAL} for ${SECONDS} s" ${fuzzer}
  -max_total_time=${SECONDS} -timeout=60 -rss_limit_mb=1024 -max_len=2048
  -print_final_stats=1 -artifact_prefix=${artifacts}/ ${corpus} ${inputs})
message(STATUS "fuzz ${HARNESS} ${REAL}: no crash, hang or failed check in ${SECONDS} s")
