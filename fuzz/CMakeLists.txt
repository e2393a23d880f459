# libFuzzer build of the harnesses (docs/ROBUSTNESS.md). A project of its own, because it needs
# clang while the main build may use gcc:
#
#   cmake -S fuzz -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz -j2
#   build-fuzz/fuzz_api_double -max_total_time=600 build-fuzz/corpus fuzz/corpus/api \
#       fuzz/regressions/api
#   python3 tools/fuzz_campaign.py --build-dir build-fuzz --seconds 60   # every harness
#
# ctest runs the same through cmake/run_fuzz.cmake (tests fuzz.build, fuzz.api.<real>,
# fuzz.short.<harness>.<real>).
cmake_minimum_required(VERSION 3.19)
project(auvmpc_fuzz LANGUAGES C)

if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the libFuzzer harness needs clang (-DCMAKE_C_COMPILER=clang)")
endif()

# auvmpc itself, both real types, libraries only.
set(AUVMPC_ALL_REAL_TYPES ON CACHE BOOL "Build both real types" FORCE)
set(AUVMPC_REAL double CACHE STRING "Real type of the auvmpc target")
# Our own harness: keep the project's -Werror (off by default under add_subdirectory).
set(AUVMPC_WERROR ON CACHE BOOL "Treat warnings as errors")
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. auvmpc EXCLUDE_FROM_ALL)
# auvmpc_apply_c_settings() reads the warning list in the caller's scope: bring the project's
# here, or the harnesses would build with no warnings at all.
get_directory_property(AUVMPC_WARNING_FLAGS DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/..
                       DEFINITION AUVMPC_WARNING_FLAGS)

include(${CMAKE_CURRENT_SOURCE_DIR}/harnesses.cmake)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(real double float)
  set(core auvmpc_${real})
  set(sim auvmpc_sim_${real})
  # The library is instrumented for coverage feedback (fuzzer-no-link) and the sanitizers,
  # without trace-cmp: clang traces floating-point comparisons too, and in this numeric code
  # that was half the run time of a solver update for feedback the fuzzer cannot use (it
  # matches bit patterns of doubles). Edge coverage and the harnesses' own integer
  # comparisons (their decoding) still guide it.
  foreach(lib ${core} ${sim})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link
                           -fno-sanitize-coverage=trace-cmp ${sanitizers})
  endforeach()
  add_executable(fuzz_api_${real} fuzz_api.c)
  # One program per entry point (fuzz_<harness>.c), sharing the decoder fuzz_decode.c.
  set(programs fuzz_api_${real})
  foreach(harness ${AUVMPC_FUZZ_HARNESSES})
    add_executable(fuzz_${harness}_${real} fuzz_${harness}.c fuzz_decode.c)
    list(APPEND programs fuzz_${harness}_${real})
  endforeach()
  foreach(exe ${programs})
    auvmpc_apply_c_settings(${exe})
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer ${sanitizers})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer ${sanitizers})
    target_link_libraries(${exe} PRIVATE ${sim} auvmpc_data)
  endforeach()
endforeach()
