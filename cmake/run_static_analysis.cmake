# ctest driver of static.cppcheck and static.clang_tidy (cmake/auvmpc_robustness.cmake): runs one
# analyser on the library (csrc/*/*.c and the public headers they include) for both real types.
# Any finding fails the test. Configuration lives in the source tree:
#   .clang-tidy               the checks (all findings are errors)
#   .cppcheck-suppressions    cppcheck suppressions, each with its reason
#
#   cmake -DTOOL=cppcheck|clang_tidy -DEXE=<path> -DSOURCE_DIR=<repo> -P run_static_analysis.cmake
cmake_minimum_required(VERSION 3.19)

foreach(required TOOL EXE SOURCE_DIR)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "run_static_analysis.cmake: ${required} is not set")
  endif()
endforeach()

file(GLOB_RECURSE sources ${SOURCE_DIR}/csrc/*.c)
list(SORT sources)
set(failed "")
foreach(flag 0 1)
  set(defines -DAUVMPC_USE_FLOAT=${flag})
  if(TOOL STREQUAL "cppcheck")
    # warning, style, performance, portability: every class but "information" (missing system
    # headers: cppcheck is not given the compiler's include paths) and unusedFunction (a
    # library's API is unused inside the library).
    set(command ${EXE} --std=c99 --language=c --enable=warning,style,performance,portability
        --inline-suppr --error-exitcode=1 --quiet
        --suppressions-list=${SOURCE_DIR}/.cppcheck-suppressions
        -I${SOURCE_DIR}/include ${defines} ${sources})
  elseif(TOOL STREQUAL "clang_tidy")
    # .clang-tidy in the source root is found from each file's directory.
    set(command ${EXE} --quiet ${sources} -- -std=c99 -I${SOURCE_DIR}/include ${defines})
  else()
    message(FATAL_ERROR "run_static_analysis.cmake: unknown TOOL '${TOOL}'")
  endif()
  list(JOIN command " " shown)
  message(STATUS "${TOOL} (AUVMPC_USE_FLOAT=${flag}): ${shown}")
  execute_process(COMMAND ${command} WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  # clang-tidy prints "N warnings generated" for suppressed system-header warnings: not
  # findings. Findings are lines "file:line:col: warning|error: ...".
  string(REGEX MATCHALL "[^\n]*:[0-9]+:[0-9]+: (warning|error|style|performance|portability)[^\n]*"
         findings "${out}\n${err}")
  if(findings OR NOT rc EQUAL 0)
    message("${out}${err}")
    list(APPEND failed "AUVMPC_USE_FLOAT=${flag}")
  else()
    message(STATUS "${TOOL} (AUVMPC_USE_FLOAT=${flag}): no findings in ${SOURCE_DIR}/csrc")
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "${TOOL} found issues (${failed})")
endif()
