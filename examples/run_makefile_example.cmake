# ctest driver of the plain-Makefile recipe (examples/README.md, "Without CMake"), against an
# installed library of real type REAL in PREFIX:
#
#   cmake -DMODE=build|mismatch -DSOURCE_DIR=<repo> -DWORK_DIR=<dir> -DPREFIX=<prefix>
#         -DREAL=float -DMAKE=<GNU make> -DC_COMPILER=<cc> -P run_makefile_example.cmake
#
# MODE=build     example.makefile: the README's Makefile block is examples/makefile/Makefile
#                word for word; `make -f examples/makefile/Makefile` in a fresh WORK_DIR (under
#                the project's warnings and -Werror, nothing defined) builds the program, which
#                runs, flies its ten steps and reports the library's real type.
# MODE=mismatch  consumer.real_mismatch: the same Makefile with CPPFLAGS=-DAUVMPC_USE_FLOAT of
#                the other real type must stop on the #error of the installed build_config.h;
#                and the example compiled against the source tree's include/ with no
#                AUVMPC_USE_FLOAT must stop on the #error of its stand-in build_config.h.
cmake_minimum_required(VERSION 3.19)

set(makefile ${SOURCE_DIR}/examples/makefile/Makefile)
file(GLOB libdir LIST_DIRECTORIES true ${PREFIX}/lib*/libauvmpc_${REAL}.a)
if(NOT libdir)
  message(FATAL_ERROR "no libauvmpc_${REAL}.a under ${PREFIX}/lib*")
endif()
list(GET libdir 0 libdir)
get_filename_component(libdir ${libdir} DIRECTORY)
set(strict "-std=c99 -O2 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Wvla -Werror")
set(make_args ${MAKE} -f ${makefile} -C ${WORK_DIR} CC=${C_COMPILER} AUVMPC_PREFIX=${PREFIX}
    AUVMPC_LIBDIR=${libdir} AUVMPC_REAL=${REAL} "CFLAGS=${strict}")

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

if(MODE STREQUAL "build")
  # The recipe shown is the recipe tested.
  file(READ ${SOURCE_DIR}/examples/README.md readme)
  file(READ ${makefile} text)
  string(FIND "${readme}" "```make\n${text}```" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "examples/README.md does not show examples/makefile/Makefile as it is "
                        "(a ```make block with the file's text, word for word)")
  endif()
  list(JOIN make_args " " shown)
  message(STATUS "${shown}")
  execute_process(COMMAND ${make_args} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "example.makefile: make failed (${rc})")
  endif()
  execute_process(COMMAND ${WORK_DIR}/auvmpc_make_example RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "example.makefile: the program failed (${rc})")
  endif()
  if(NOT out MATCHES "real type ${REAL},")
    message(FATAL_ERROR "example.makefile: the program did not see the real type ${REAL}")
  endif()
  message(STATUS "example.makefile (${REAL}, nothing defined): built and ran")
  return()
endif()

if(NOT MODE STREQUAL "mismatch")
  message(FATAL_ERROR "run_makefile_example.cmake: unknown MODE '${MODE}'")
endif()
if(REAL STREQUAL "float")
  set(other 0)
  set(other_real double)
else()
  set(other 1)
  set(other_real float)
endif()
# 1. The installed headers of the REAL library, compiled as the other real type.
execute_process(COMMAND ${make_args} CPPFLAGS=-DAUVMPC_USE_FLOAT=${other}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the ${REAL} library's headers compiled with -DAUVMPC_USE_FLOAT=${other}")
endif()
if(NOT "${out}${err}" MATCHES "AUVMPC_USE_FLOAT contradicts the real type of the library, which was built for ${REAL}")
  message(FATAL_ERROR "the build failed, but not on the #error of auvmpc/build_config.h")
endif()
message(STATUS "${REAL} library, -DAUVMPC_USE_FLOAT=${other}: refused at compile time")
# 2. The source tree's headers (no record of any library's real type), nothing defined.
execute_process(COMMAND ${C_COMPILER} -std=c99 -fsyntax-only -I${SOURCE_DIR}/include
                        -I${PREFIX}/include ${SOURCE_DIR}/examples/makefile/main.c
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the source tree's headers compiled without AUVMPC_USE_FLOAT")
endif()
if(NOT "${out}${err}" MATCHES "these are the headers of the source tree, which do not know the real type")
  message(FATAL_ERROR "the compilation failed, but not on the #error of include/auvmpc/build_config.h")
endif()
message(STATUS "source-tree headers without AUVMPC_USE_FLOAT: refused at compile time")
