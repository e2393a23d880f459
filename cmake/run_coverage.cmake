# Driver of the auvmpc_coverage target (cmake/auvmpc_robustness.cmake, AUVMPC_COVERAGE=ON builds):
# clears the counters, runs the tests whose labels match LABELS, and writes the gcovr report of
# csrc/ (lines and branches):
#   <build>/coverage/summary.txt    line coverage per file, then branch coverage per file
#   <build>/coverage/index.html     annotated sources
#
#   cmake -DSOURCE_DIR=... -DBINARY_DIR=... -DGCOVR=... [-DGCOV=gcov] [-DLABELS=regex]
#         -P run_coverage.cmake
cmake_minimum_required(VERSION 3.19)

if(NOT GCOVR)
  message(FATAL_ERROR "gcovr not found: apt-get install gcovr, or python3 -m pip install gcovr, "
                      "then configure again")
endif()
if(NOT LABELS)
  set(LABELS "^c$")
endif()
if(NOT GCOV)
  set(GCOV gcov)
endif()

file(GLOB_RECURSE counters ${BINARY_DIR}/*.gcda)
if(counters)
  file(REMOVE ${counters})
endif()

# The fast mode of the long survey: coverage needs the code paths, not the ten hours.
set(ENV{AUVMPC_LONG_MISSION_HOURS} 1)
message(STATUS "coverage: running the tests labelled ${LABELS}")
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${BINARY_DIR} -L ${LABELS} -j 2
                        --output-on-failure
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(WARNING "some tests failed (${rc}); the coverage below is of what ran")
endif()

set(out ${BINARY_DIR}/coverage)
file(MAKE_DIRECTORY ${out})
set(common --root ${SOURCE_DIR} --filter ${SOURCE_DIR}/csrc/ --gcov-executable ${GCOV}
           --exclude-unreachable-branches ${BINARY_DIR})
execute_process(COMMAND ${GCOVR} ${common} --txt ${out}/lines.txt
                        --html-details ${out}/index.html --print-summary
                RESULT_VARIABLE rc OUTPUT_VARIABLE summary)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gcovr failed (${rc})")
endif()
execute_process(COMMAND ${GCOVR} ${common} --branches --txt ${out}/branches.txt
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gcovr failed (${rc})")
endif()
file(READ ${out}/lines.txt lines)
file(READ ${out}/branches.txt branches)
file(WRITE ${out}/summary.txt "${lines}\n${branches}")
message("${lines}\n${branches}\n${summary}")
message(STATUS "coverage report: ${out}/summary.txt, ${out}/index.html")
