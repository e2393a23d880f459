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
#   MODE=size    the size and memory report (size_report.sh) of BUILD_TYPE and of every type
#                in SIZE_BUILD_TYPES_TEXT (comma-separated; default RelWithDebInfo,MinSizeRel,
#                built in WORK_DIR's sibling m4-<type>): library code as linked (from the map,
#                per object and function), struct sizes (M4 from the image build, host
#                float/double from HOST_SIZES_FLOAT/_DOUBLE), stack depth (static analysis and,
#                with QEMU, the painted high-water mark), libm members; then a summary table
#                checked against FLASH_BUDGET_<type>, STACK_BUDGET and RAM_BUDGET.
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
# Configures and builds the image of build type `type` in `dir`; sets `image`.
macro(build_image dir type what)
  set(configure_args -S ${SOURCE_DIR}/embedded -B ${dir} -G ${GENERATOR}
      -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN_FILE} -DAUVMPC_ARM_TOOLCHAIN_PREFIX=${ARM_PREFIX}
      -DCMAKE_BUILD_TYPE=${type} -DAUVMPC_SOURCE_DIR=${SOURCE_DIR}
      -DAUVMPC_IMAGE_PARITY_MATH=${PARITY_MATH})
  if(MAKE_PROGRAM)
    list(APPEND configure_args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
  endif()
  run_step("configure the ${what}" ${CMAKE_COMMAND} ${configure_args})
  run_step("build the ${what}" ${CMAKE_COMMAND} --build ${dir} --parallel 4)
  set(image ${dir}/auvmpc_m4_mission.elf)
endmacro()
build_image(${WORK_DIR} ${BUILD_TYPE} "image")
set(archive ${WORK_DIR}/auvmpc/libauvmpc_float.a)
set(objects_dir ${WORK_DIR}/auvmpc/CMakeFiles/auvmpc_float.dir/csrc)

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
  # The image of BUILD_TYPE (built above, full report), then every other type of
  # SIZE_BUILD_TYPES (default: -O2 and -Os) in a sibling directory m4-<type> (linked code and
  # stack only), then one summary table. FLASH_BUDGET_<type>, STACK_BUDGET and RAM_BUDGET
  # (bytes, 0 or unset: none) are checked in the table.
  if(DEFINED SIZE_BUILD_TYPES_TEXT)
    string(REPLACE "," ";" SIZE_BUILD_TYPES "${SIZE_BUILD_TYPES_TEXT}")
  elseif(NOT DEFINED SIZE_BUILD_TYPES)
    set(SIZE_BUILD_TYPES RelWithDebInfo MinSizeRel)
  endif()
  get_filename_component(work_parent ${WORK_DIR} DIRECTORY)
  set(summary ${work_parent}/m4-size-summary.txt)
  file(WRITE ${summary} "")
  set(types ${BUILD_TYPE})
  foreach(type ${SIZE_BUILD_TYPES})
    if(NOT type IN_LIST types)
      list(APPEND types ${type})
    endif()
  endforeach()
  foreach(type ${types})
    if(type STREQUAL BUILD_TYPE)
      set(dir ${WORK_DIR})
      set(image ${WORK_DIR}/auvmpc_m4_mission.elf)
      set(brief 0)
    else()
      set(dir ${work_parent}/m4-${type})
      set(brief 1)
      build_image(${dir} ${type} "${type} image")
    endif()
    set(run_out "")
    if(QEMU)
      set(run_out ${dir}/mission_m4_size.txt)
      run_qemu(${run_out})
    endif()
    set(flash_budget 0)
    if(DEFINED FLASH_BUDGET_${type})
      set(flash_budget ${FLASH_BUDGET_${type}})
    endif()
    if(NOT DEFINED STACK_BUDGET)
      set(STACK_BUDGET 0)
    endif()
    if(NOT DEFINED RAM_BUDGET)
      set(RAM_BUDGET 0)
    endif()
    # cmake -E env drops empty arguments: "-" stands for none
    foreach(var HOST_SIZES_FLOAT HOST_SIZES_DOUBLE run_out)
      set(arg_${var} "${${var}}")
      if(arg_${var} STREQUAL "")
        set(arg_${var} "-")
      endif()
    endforeach()
    run_step("size report (${type})" ${CMAKE_COMMAND} -E env BRIEF=${brief}
             FLASH_BUDGET=${flash_budget} STACK_BUDGET=${STACK_BUDGET} RAM_BUDGET=${RAM_BUDGET}
             SUMMARY_FILE=${summary}
             sh ${SOURCE_DIR}/embedded/size_report.sh
             "${ARM_PREFIX}" "${dir}" "${arg_HOST_SIZES_FLOAT}" "${arg_HOST_SIZES_DOUBLE}"
             "${PYTHON}" "${arg_run_out}")
  endforeach()
  file(READ ${summary} table)
  message("\n== summary (library code as linked into the image: .text + .rodata of libauvmpc.a "
          "members from the map, libm and libc excluded; stack of one auvmpc_autopilot_step)\n"
          "${table}")
else()
  message(FATAL_ERROR "run_m4.cmake: unknown MODE '${MODE}'")
endif()
