# ctest script: fails if any object of ARCHIVE references a heap function.
# Usage: cmake -DNM=<nm> -DARCHIVE=<lib.a> -P check_no_heap.cmake
execute_process(COMMAND ${NM} -u ${ARCHIVE} OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${ARCHIVE} (${rc})")
endif()
string(REGEX MATCHALL "[ \t]U[ \t]+_?(malloc|calloc|realloc|free|aligned_alloc|posix_memalign)\n"
       hits "${undefined}\n")
if(hits)
  message(FATAL_ERROR "heap functions referenced by ${ARCHIVE}:\n${hits}")
endif()
string(REGEX MATCHALL "[^\n]*\n" lines "${undefined}")
list(LENGTH lines n)
message(STATUS "${ARCHIVE}: no heap function among ${n} lines of undefined symbols")
