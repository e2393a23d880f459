# Driver of the embedded checks (registered by cmake/auvmpc_embedded.cmake), run as
#   cmake -DMODE=<mode> -D... -P embedded/run_m4.cmake
#
# Every mode first configures and builds the image project embedded/ with the cross toolchain
# in WORK_DIR (kept between runs, so later runs only rebuild what changed), then:
#   MODE=parity  checks the library for double arithmetic (check_no_double.cmake), runs the
#                image under QEMU (TIMEOUT seconds) and the host twin HOST_TWIN, and compares
#                them with compare_m4.py (EXACT=ON: bit for bit). PARITY_MATH=ON builds the
#                image with parity_math.h (the twin must be built the same way).
#   MODE=bench   runs the image under QEMU with the instruction-counting plugin PLUGIN between
#                marker_begin and marker_end, then m4_report.py insn.
#   MODE=size    the size and memory report (size_report.sh): library sections, struct sizes
#                (M4 from the image build, host float/double from HOST_SIZES_FLOAT/_DOUBLE),
#                stack depth (static analysis and, with QEMU, the painted high-water mark),
#                libm members.
# Common: SOURCE_DIR, WORK_DIR, TOOLCHAIN_FILE, ARM_PREFIX (e.g. /usr/bin/arm-none-eabi-),
# BUILD_TYPE, GENERATOR, MAKE_PROGRAM (may be empty), PYTHON, QEMU, TIMEOUT.
cmake_minimum_required(VERSION 3.19)

include(${CMAKE_CURRENT_LIST_DIR}/../cmake/auvmpc_run_step.cmake)

# Runs the image under QEMU with extra arguments (ARGN), stdout into `out`.
function(run_qemu out)
  set(command ${QEMU} -M mps2-an386 -nographic -monitor none -serial none
      -semihosting-config enable=on,target=native ${ARGN} -kernel ${image})
  list(JOIN command " " shown)
  message(STATUS "qemu: ${shown} > ${out}")
  execute_process(COMMAND ${command} OUTPUT_FILE ${out} ERROR_VARIABLE err
                  RESULT_VARIABLE rc TIMEOUT ${TIMEOUT})
  if(NOT rc EQUAL 0)
    file(READ ${out} text LIMIT 2000)
    message(FATAL_ERROR "the image failed under QEMU (${rc}):\n${err}\n${text}")
  endif()
endfunction()

foreach(var MODE SOURCE_DIR WORK_DIR TOOLCHAIN_FILE ARM_PREFIX BUILD_TYPE GENERATOR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_m4.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT DEFINED TIMEOUT)
  set(TIMEOUT 300)
endif()
if(NOT DEFINED PARITY_MATH)
  set(PARITY_MATH OFF)
endif()

# ---- the image ------------------------------------------------------------------------------
set(configure_args -S ${SOURCE_DIR}/embedded -B ${WORK_DIR} -G ${GENERATOR}
    -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN_FILE} -DAUVMPC_ARM_TOOLCHAIN_PREFIX=${ARM_PREFIX}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DAUVMPC_SOURCE_DIR=${SOURCE_DIR}
    -DAUVMPC_IMAGE_PARITY_MATH=${PARITY_MATH})
if(MAKE_PROGRAM)
  list(APPEND configure_args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
run_step("configure the image" ${CMAKE_COMMAND} ${configure_args})
run_step("build the image" ${CMAKE_COMMAND} --build ${WORK_DIR} --parallel 4)
set(image ${WORK_DIR}/auvmpc_m4_mission.elf)
# The image build's library target is auvmpc_float (embedded/CMakeLists.txt, AUVMPC_REAL float).
set(archive ${WORK_DIR}/auvmpc/libauvmpc_float.a)

if(MODE STREQUAL "parity")
  foreach(var QEMU HOST_TWIN PYTHON)
    if(NOT ${var})
      message(FATAL_ERROR "run_m4.cmake: ${var} is not set")
    endif()
  endforeach()
  if(NOT PARITY_MATH)
    run_step("no double arithmetic" ${CMAKE_COMMAND} -DNM=${ARM_PREFIX}nm -DARCHIVE=${archive}
             -DELF=${image} -P ${SOURCE_DIR}/embedded/check_no_double.cmake)
  endif()
  set(m4_out ${WORK_DIR}/mission_m4.txt)
  set(host_out ${WORK_DIR}/mission_host.txt)
  run_qemu(${m4_out})
  message(STATUS "host twin: ${HOST_TWIN} > ${host_out}")
  execute_process(COMMAND ${HOST_TWIN} OUTPUT_FILE ${host_out} RESULT_VARIABLE rc
                  TIMEOUT ${TIMEOUT})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the host twin failed (${rc})")
  endif()
  set(compare ${PYTHON} ${SOURCE_DIR}/embedded/compare_m4.py ${m4_out} ${host_out}
      --params ${SOURCE_DIR}/data/c_auv4_surrogate.json)
  if(EXACT)
    list(APPEND compare --exact)
  endif()
  run_step("compare" ${compare})
  file(STRINGS ${m4_out} end REGEX "^E ")
  message(STATUS "M4 image: ${end}")
elseif(MODE STREQUAL "bench")
  foreach(var QEMU PLUGIN PYTHON)
    if(NOT ${var})
      message(FATAL_ERROR "run_m4.cmake: ${var} is not set")
    endif()
  endforeach()
  execute_process(COMMAND ${ARM_PREFIX}nm ${image} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  string(REGEX MATCH "([0-9a-fA-F]+) [Tt] marker_begin\n" m "${symbols}")
  set(begin ${CMAKE_MATCH_1})
  string(REGEX MATCH "([0-9a-fA-F]+) [Tt] marker_end\n" m "${symbols}")
  set(end ${CMAKE_MATCH_1})
  if(NOT begin OR NOT end)
    message(FATAL_ERROR "no marker_begin / marker_end in ${image}")
  endif()
  set(counts ${WORK_DIR}/insn_counts.txt)
  set(run_out ${WORK_DIR}/mission_m4_bench.txt)
  run_qemu(${run_out} -plugin ${PLUGIN},begin=0x${begin},end=0x${end},out=${counts})
  run_step("instruction report" ${PYTHON} ${SOURCE_DIR}/embedded/m4_report.py insn
           --counts ${counts} --run ${run_out} --mhz 168 --cpi 1.3)
  message(STATUS "per-update counts: ${counts}; per-step lines: ${run_out}")
elseif(MODE STREQUAL "size")
  set(run_out "")
  if(QEMU)
    set(run_out ${WORK_DIR}/mission_m4_size.txt)
    run_qemu(${run_out})
  endif()
  run_step("size report" sh ${SOURCE_DIR}/embedded/size_report.sh
           "${ARM_PREFIX}" "${WORK_DIR}" "${HOST_SIZES_FLOAT}" "${HOST_SIZES_DOUBLE}"
           "${PYTHON}" "${run_out}")
else()
  message(FATAL_ERROR "run_m4.cmake: unknown MODE '${MODE}'")
endif()
