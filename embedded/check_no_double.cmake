# No software-emulated double in a float build for a single-precision FPU (Cortex-M4F).
#
#   cmake -DNM=arm-none-eabi-nm -DARCHIVE=<libauvmpc_float.a> [-DELF=<image.elf>] -P check_no_double.cmake
#
# ARCHIVE: no object may reference a double helper of the run-time ABI (__aeabi_d*, the
# float<->double and int<->double conversions, libgcc's __*df* names) or a double libm
# function (sin, cos, ..., the names without the f suffix). The undefined symbols are listed
# per object, so the message names the file to fix (then `arm-none-eabi-objdump -dr` on it
# gives the line). ELF (optional): the linked image must not contain any of the helpers
# either, whoever pulled them in (newlib's float libm for this FPU uses none).
cmake_minimum_required(VERSION 3.19)

set(helpers "__aeabi_d[a-z0-9]+|__aeabi_(f|i|ui|l|ul)2d|__[a-z]+df[0-9]|__(extend|trunc)[a-z]*df[a-z0-9]*|__(fix|fixuns)df[a-z]+|__float(un)?[a-z]*df")
set(libm "sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|exp|expm1|log|log1p|pow|sqrt|fabs|fmod|floor|ceil|round|hypot|cbrt|ldexp|frexp|modf|copysign|fmin|fmax|trunc|nearbyint|rint")

execute_process(COMMAND ${NM} -A -u ${ARCHIVE} OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${ARCHIVE} (${rc})")
endif()
string(REGEX MATCHALL "[^\n]*[ \t]U[ \t]+(${helpers}|${libm})\n" hits "${undefined}\n")
if(hits)
  string(REPLACE ";" "" hits "${hits}")
  message(FATAL_ERROR "double arithmetic referenced in the float build ${ARCHIVE}:\n${hits}")
endif()
string(REGEX MATCHALL "[^\n]*\n" lines "${undefined}")
list(LENGTH lines n)
message(STATUS "${ARCHIVE}: no double helper or double libm call among ${n} undefined symbols")

if(ELF)
  execute_process(COMMAND ${NM} ${ELF} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${ELF} (${rc})")
  endif()
  string(REGEX MATCHALL "[^\n]* [TtWU] (${helpers})\n" hits "${symbols}\n")
  if(hits)
    string(REPLACE ";" "" hits "${hits}")
    message(FATAL_ERROR "software double helpers linked into ${ELF}:\n${hits}")
  endif()
  message(STATUS "${ELF}: no software double helper linked")
endif()
