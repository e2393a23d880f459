# Robustness tooling (docs/ROBUSTNESS.md), included by the top-level CMakeLists.txt right after
# auvmpc_variants.cmake, before any target exists; its last line calls
# auvmpc_robustness_register() once every target exists.
#
# Options
#   AUVMPC_SANITIZE  build the firmware and simulator libraries and the C test programs with
#                    AddressSanitizer + UndefinedBehaviorSanitizer (AUVMPC_SANITIZE_FLAGS).
#                    The Python harness's shared libraries are never sanitized: Python cannot
#                    load them without LD_PRELOAD of the sanitizer runtime.
#   AUVMPC_COVERAGE  the same targets (and the Python libraries) with gcov instrumentation, and
#                    the target auvmpc_coverage (gcovr line and branch report of csrc/).
#
# ctest tests registered in a top-level build with tests on (each skipped with a message when
# its tool is missing):
#   sanitize.c_tests         configures, builds and runs the C tests (whole missions included)
#                            in <build>/sanitize with -DAUVMPC_SANITIZE=ON
#   valgrind.mission         valgrind memcheck of whole missions with faults (test_faults)
#   fuzz.build               the libFuzzer harnesses, fuzz/fuzz_api.c and one per entry point
#                            (fuzz/harnesses.cmake), built with clang in <build>/fuzz
#                            (fuzz/CMakeLists.txt)
#   fuzz.api.<real>          runs fuzz_api for AUVMPC_FUZZ_SECONDS from fuzz/corpus/api
#   fuzz.short.<h>.<real>    runs harness <h> for AUVMPC_FUZZ_SHORT_SECONDS from fuzz/corpus/<h>
#   fuzz.regressions.<real>  replays fuzz/corpus/api and fuzz/regressions/api through fuzz_api.c
#                            built with the project's compiler (also in the sanitized build)
#   fuzz.replay.<h>.<real>   the same for harness <h>: fuzz/corpus/<h>, fuzz/regressions/<h>
#                            (label fuzz_replay: the coverage of the campaign's corpus)
#   static.cppcheck          cppcheck on csrc/ and include/ (.cppcheck-suppressions)
#   static.clang_tidy        clang-tidy on csrc/ and include/ (.clang-tidy)
#
# The instrumentation (auvmpc_robustness_instrument() on each library and test program) and the
# tests above are added by auvmpc_robustness_register(), which the top-level CMakeLists.txt calls
# at its end, when every target of the project exists.

option(AUVMPC_SANITIZE "Build the libraries and C tests with ASan + UBSan" OFF)
option(AUVMPC_COVERAGE "Build the libraries and tests with gcov instrumentation" OFF)
set(AUVMPC_SANITIZE_FLAGS
    "-fsanitize=address,undefined;-fno-sanitize-recover=all;-fno-omit-frame-pointer"
    CACHE STRING "Compile and link flags of AUVMPC_SANITIZE (a CMake list)")
set(AUVMPC_COVERAGE_FLAGS "--coverage" CACHE STRING
    "Compile and link flags of AUVMPC_COVERAGE (a CMake list)")
set(AUVMPC_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz.api.<real> test fuzzes")
set(AUVMPC_FUZZ_SHORT_SECONDS 2 CACHE STRING
    "Seconds each fuzz.short.<harness>.<real> test fuzzes (16 tests)")
include(${CMAKE_CURRENT_LIST_DIR}/../fuzz/harnesses.cmake OPTIONAL)
set(AUVMPC_SANITIZE_BUILD_TYPE "RelWithDebInfo" CACHE STRING
    "CMake build type of the sanitized sub-build of sanitize.c_tests")

if((AUVMPC_SANITIZE OR AUVMPC_COVERAGE) AND NOT CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  message(FATAL_ERROR "AUVMPC_SANITIZE and AUVMPC_COVERAGE need gcc or clang, not "
                      "${CMAKE_C_COMPILER_ID}")
endif()
if(AUVMPC_SANITIZE AND AUVMPC_COVERAGE)
  message(FATAL_ERROR "AUVMPC_SANITIZE and AUVMPC_COVERAGE are separate builds: pick one")
endif()

# Adds the flags of the active modes to one target. A static library passes its link flags on
# to whatever links it (build tree only: an installed package never carries them).
function(auvmpc_robustness_instrument target)
  set(flags "")
  if(AUVMPC_SANITIZE)
    list(APPEND flags ${AUVMPC_SANITIZE_FLAGS})
  endif()
  if(AUVMPC_COVERAGE)
    list(APPEND flags ${AUVMPC_COVERAGE_FLAGS})
  endif()
  if(NOT flags OR NOT TARGET ${target})
    return()
  endif()
  get_target_property(type ${target} TYPE)
  target_compile_options(${target} PRIVATE ${flags})
  if(type STREQUAL "STATIC_LIBRARY")
    target_link_options(${target} INTERFACE "$<BUILD_INTERFACE:${flags}>")
  elseif(type MATCHES "EXECUTABLE|SHARED_LIBRARY|MODULE_LIBRARY")
    target_link_options(${target} PRIVATE ${flags})
  endif()
endfunction()

# A test that only prints why it cannot run; ctest reports it as skipped (not as passed).
function(auvmpc_skipped_test name why)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${why}")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: " LABELS "robustness")
  message(STATUS "auvmpc: ${name} skipped: ${why}")
endfunction()

# Whether clang can build a libFuzzer program (clang plus its compiler-rt fuzzer runtime;
# Debian: clang libclang-rt-<version>-dev). Cached per compiler path.
function(auvmpc_find_libfuzzer out_clang)
  find_program(AUVMPC_FUZZ_CLANG NAMES clang clang-18 clang-17 clang-16 clang-15 clang-14
               DOC "clang for the libFuzzer harness")
  set(${out_clang} "" PARENT_SCOPE)
  if(NOT AUVMPC_FUZZ_CLANG)
    return()
  endif()
  if(NOT DEFINED AUVMPC_FUZZ_CLANG_OK OR NOT AUVMPC_FUZZ_CLANG_CHECKED STREQUAL AUVMPC_FUZZ_CLANG)
    set(dir ${PROJECT_BINARY_DIR}/CMakeFiles/auvmpc_libfuzzer_check)
    file(MAKE_DIRECTORY ${dir})
    file(WRITE ${dir}/probe.c "#include <stddef.h>\n#include <stdint.h>\n"
               "int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)"
               " { (void)d; (void)n; return 0; }\n")
    execute_process(COMMAND ${AUVMPC_FUZZ_CLANG} -fsanitize=fuzzer,address,undefined
                            ${dir}/probe.c -o ${dir}/probe
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(ok ON)
    else()
      set(ok OFF)
    endif()
    set(AUVMPC_FUZZ_CLANG_OK ${ok} CACHE INTERNAL "clang links -fsanitize=fuzzer")
    set(AUVMPC_FUZZ_CLANG_CHECKED ${AUVMPC_FUZZ_CLANG} CACHE INTERNAL "clang checked")
  endif()
  if(AUVMPC_FUZZ_CLANG_OK)
    set(${out_clang} ${AUVMPC_FUZZ_CLANG} PARENT_SCOPE)
  endif()
endfunction()

# The replay program of the fuzz harness, per real type, with the project's compiler.
function(auvmpc_add_fuzz_replay)
  foreach(real ${AUVMPC_REALS})
    set(sim auvmpc_sim_${real})
    if(NOT TARGET ${sim})
      continue()
    endif()
    set(exe fuzz_replay_${real})
    add_executable(${exe} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_api.c
                          ${PROJECT_SOURCE_DIR}/fuzz/replay_main.c)
    auvmpc_apply_c_settings(${exe})
    target_link_libraries(${exe} PRIVATE ${sim} auvmpc_data)
    add_test(NAME fuzz.regressions.${real}
      COMMAND ${exe} ${PROJECT_SOURCE_DIR}/fuzz/corpus/api
              ${PROJECT_SOURCE_DIR}/fuzz/regressions/api)
    set_tests_properties(fuzz.regressions.${real} PROPERTIES LABELS "c;fuzz;${real}")
    # One replay program per entry-point harness; its test replays the directories that exist
    # (a harness without findings has no regressions directory).
    foreach(harness ${AUVMPC_FUZZ_HARNESSES})
      set(exe fuzz_replay_${harness}_${real})
      add_executable(${exe} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${harness}.c
                            ${PROJECT_SOURCE_DIR}/fuzz/fuzz_decode.c
                            ${PROJECT_SOURCE_DIR}/fuzz/replay_main.c)
      auvmpc_apply_c_settings(${exe})
      target_link_libraries(${exe} PRIVATE ${sim} auvmpc_data)
      set(dirs "")
      foreach(dir corpus regressions)
        if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/fuzz/${dir}/${harness})
          list(APPEND dirs ${PROJECT_SOURCE_DIR}/fuzz/${dir}/${harness})
        endif()
      endforeach()
      if(dirs)
        add_test(NAME fuzz.replay.${harness}.${real} COMMAND ${exe} ${dirs})
        set_tests_properties(fuzz.replay.${harness}.${real} PROPERTIES
          LABELS "c;fuzz;fuzz_replay;${real}")
      endif()
    endforeach()
  endforeach()
endfunction()

# The tests that drive other tools or sub-builds (top-level build only, not inside the
# sanitized or coverage builds themselves).
function(auvmpc_add_tool_tests)
  set(src ${PROJECT_SOURCE_DIR})
  set(bin ${PROJECT_BINARY_DIR})

  # ---- the C tests under ASan + UBSan, in a sub-build -----------------------------------------
  add_test(NAME sanitize.c_tests
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${src} -DWORK_DIR=${bin}/sanitize
            -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
            -DC_COMPILER=${CMAKE_C_COMPILER} -DBUILD_TYPE=${AUVMPC_SANITIZE_BUILD_TYPE}
            -DREAL=${AUVMPC_REAL} -DPARALLEL=2
            -P ${src}/cmake/run_sanitized_tests.cmake)
  set_tests_properties(sanitize.c_tests PROPERTIES
    LABELS "robustness;sanitize" TIMEOUT 1500 COST 1000)

  # ---- valgrind memcheck of whole missions (nominal and with faults) --------------------------
  find_program(AUVMPC_VALGRIND valgrind)
  set(faults "")
  foreach(real double float)
    if(NOT faults AND TARGET test_faults_${real})
      set(faults test_faults_${real})
      set(faults_real ${real})
    endif()
  endforeach()
  if(AUVMPC_VALGRIND AND faults)
    add_test(NAME valgrind.mission
      COMMAND ${AUVMPC_VALGRIND} --error-exitcode=1 --leak-check=full
              --errors-for-leak-kinds=definite,indirect,possible
              $<TARGET_FILE:${faults}> nonfinite diverge)
    set_tests_properties(valgrind.mission PROPERTIES
      LABELS "robustness;valgrind;${faults_real}" TIMEOUT 900 COST 900)
  elseif(NOT AUVMPC_VALGRIND)
    auvmpc_skipped_test(valgrind.mission "valgrind not found (Debian: valgrind)")
  endif()

  # ---- libFuzzer ------------------------------------------------------------------------------
  auvmpc_find_libfuzzer(clang)
  if(clang)
    set(fuzz_args -DSOURCE_DIR=${src} -DWORK_DIR=${bin}/fuzz -DCLANG=${clang}
                  -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM})
    add_test(NAME fuzz.build
      COMMAND ${CMAKE_COMMAND} -DMODE=build ${fuzz_args} -P ${src}/cmake/run_fuzz.cmake)
    set_tests_properties(fuzz.build PROPERTIES
      LABELS "robustness;fuzz" TIMEOUT 600 COST 800 FIXTURES_SETUP auvmpc_fuzzer)
    foreach(real double float)
      add_test(NAME fuzz.api.${real}
        COMMAND ${CMAKE_COMMAND} -DMODE=run -DREAL=${real} -DSECONDS=${AUVMPC_FUZZ_SECONDS}
                ${fuzz_args} -P ${src}/cmake/run_fuzz.cmake)
      set_tests_properties(fuzz.api.${real} PROPERTIES
        LABELS "robustness;fuzz;${real}" TIMEOUT 900 COST 700
        FIXTURES_REQUIRED auvmpc_fuzzer)
      # a short run of every entry-point harness: the corpus replayed under the sanitizers,
      # then a few seconds of new inputs
      foreach(harness ${AUVMPC_FUZZ_HARNESSES})
        add_test(NAME fuzz.short.${harness}.${real}
          COMMAND ${CMAKE_COMMAND} -DMODE=run -DHARNESS=${harness} -DREAL=${real}
                  -DSECONDS=${AUVMPC_FUZZ_SHORT_SECONDS} ${fuzz_args}
                  -P ${src}/cmake/run_fuzz.cmake)
        set_tests_properties(fuzz.short.${harness}.${real} PROPERTIES
          LABELS "robustness;fuzz;${real}" TIMEOUT 300 FIXTURES_REQUIRED auvmpc_fuzzer)
      endforeach()
    endforeach()
  else()
    foreach(name fuzz.api fuzz.short)
      auvmpc_skipped_test(${name}
        "clang with libFuzzer not found (Debian: clang libclang-rt-14-dev, or the clang version's rt package)")
    endforeach()
  endif()

  # ---- static analysis ------------------------------------------------------------------------
  find_program(AUVMPC_CPPCHECK cppcheck)
  find_program(AUVMPC_CLANG_TIDY NAMES clang-tidy clang-tidy-18 clang-tidy-17 clang-tidy-16
               clang-tidy-15 clang-tidy-14)
  foreach(tool cppcheck clang_tidy)
    string(TOUPPER ${tool} var)
    if(AUVMPC_${var})
      add_test(NAME static.${tool}
        COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} -DEXE=${AUVMPC_${var}} -DSOURCE_DIR=${src}
                -P ${src}/cmake/run_static_analysis.cmake)
      set_tests_properties(static.${tool} PROPERTIES LABELS "robustness;static" TIMEOUT 600)
    else()
      string(REPLACE "_" "-" pkg ${tool})
      auvmpc_skipped_test(static.${tool} "${pkg} not found (Debian: ${pkg})")
    endif()
  endforeach()
endfunction()

# The coverage report target (AUVMPC_COVERAGE builds).
function(auvmpc_add_coverage_target)
  find_program(AUVMPC_GCOVR gcovr)
  set(gcov_exe gcov)
  if(CMAKE_C_COMPILER_ID STREQUAL "Clang")
    set(gcov_exe "llvm-cov gcov")
  endif()
  add_custom_target(auvmpc_coverage
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
            -DGCOVR=${AUVMPC_GCOVR} -DGCOV=${gcov_exe} -DLABELS=${AUVMPC_COVERAGE_LABELS}
            -P ${PROJECT_SOURCE_DIR}/cmake/run_coverage.cmake
    COMMENT "Line and branch coverage of csrc/ by the tests labelled ${AUVMPC_COVERAGE_LABELS}"
    USES_TERMINAL VERBATIM)
endfunction()
set(AUVMPC_COVERAGE_LABELS "^(c|python)$" CACHE STRING
    "ctest label regex of the tests auvmpc_coverage runs")

# Called explicitly at the end of the top-level CMakeLists.txt, when every target exists.
function(auvmpc_robustness_register)
  if(AUVMPC_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/fuzz/fuzz_api.c)
    auvmpc_add_fuzz_replay()
  endif()
  if(AUVMPC_SANITIZE OR AUVMPC_COVERAGE)
    set(targets "")
    foreach(real ${AUVMPC_REALS})
      list(APPEND targets auvmpc_${real} auvmpc_sim_${real} fuzz_replay_${real})
      foreach(harness ${AUVMPC_FUZZ_HARNESSES})
        list(APPEND targets fuzz_replay_${harness}_${real})
      endforeach()
    endforeach()
    if(AUVMPC_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
      get_property(test_targets DIRECTORY ${PROJECT_SOURCE_DIR}/tests
                   PROPERTY BUILDSYSTEM_TARGETS)
      foreach(t ${test_targets})
        get_target_property(type ${t} TYPE)
        # the test programs and the fixture library they share (tests/c/fixture.c)
        if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY)$")
          list(APPEND targets ${t})
        endif()
      endforeach()
    endif()
    if(AUVMPC_COVERAGE)
      list(APPEND targets auvmpc_py_double auvmpc_py_float)
    endif()
    foreach(t ${targets})
      auvmpc_robustness_instrument(${t})
    endforeach()
  endif()
  if(AUVMPC_COVERAGE)
    auvmpc_add_coverage_target()
  endif()
  if(AUVMPC_BUILD_TESTS AND AUVMPC_TOP_LEVEL AND NOT AUVMPC_SANITIZE AND NOT AUVMPC_COVERAGE)
    auvmpc_add_tool_tests()
  endif()
endfunction()
