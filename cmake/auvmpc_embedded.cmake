# Embedded proof on a Cortex-M4F, included at the end of the top-level CMakeLists.txt.
#
# Host programs (always, when the real types they need are built):
#   auvmpc_sizes_float, auvmpc_sizes_double  sizeof of every workspace struct (embedded/sizes.c)
#   auvmpc_ranges                            magnitudes over the Table 2 mission for a
#                                            fixed-point port (embedded/ranges.c, double)
# With arm-none-eabi-gcc (and qemu-system-arm and Python 3 where noted), the image project
# embedded/ is cross-built in <build>/embedded/m4-<build type> by embedded/run_m4.cmake:
#   ctest embedded.m4_mission   (qemu, python) the image flies t = 0..520 s of Table 2 under
#                               QEMU mps2-an386; no double arithmetic in the library; the host
#                               twin auvmpc_m4_mission_host (same m4_mission.c, host float
#                               build) switches waypoints at the same steps, commands agree
#   ctest embedded.m4_bitexact  (qemu, python) the same with parity_math.h on both sides (the
#                               double libm rounded to float): every step bit-identical
#   target auvmpc_m4_insn_bench (qemu, python) instructions per control update (QEMU plugin
#                               embedded/qemu_insn_plugin.c), median, max, estimated ms
#   target auvmpc_size_report   (python; qemu for the measured stack) for AUVMPC_M4_BUILD_TYPE
#                               and AUVMPC_M4_SIZE_BUILD_TYPES (-O2, -Os): library code as
#                               linked (per object and function, and why it is linked), stack
#                               depth (call graph, measured), struct sizes, libm members, and a
#                               summary table against the AUVMPC_M4_*_BUDGET values
# Without the tools the tests are not registered and a status message says why.
# AUVMPC_M4_BUILD_TYPE picks the optimisation of the image (default: Release, as the host).

# Host-side tooling of the top-level build only: not when auvmpc is a subdirectory (of a
# firmware, or of embedded/ itself) nor in a cross build, where these are no host programs.
if(NOT AUVMPC_TOP_LEVEL OR CMAKE_CROSSCOMPILING)
  return()
endif()

set(AUVMPC_M4_BUILD_TYPE "Release" CACHE STRING
    "CMake build type of the cross-built M4 image (Release, MinSizeRel, RelWithDebInfo, ...)")
set(AUVMPC_M4_TIMEOUT 300 CACHE STRING "Seconds one QEMU run of the M4 image may take")
# The size report covers AUVMPC_M4_BUILD_TYPE and these (each in <build>/embedded/m4-<type>),
# with these budgets (bytes; 0: none): library code as linked (.text + .rodata, libm and libc
# excluded) at -O2 and -Os, the stack of one step (call graph and measured), and
# sizeof(auvmpc_autopilot) with N_MAX 25, KMAX_MAX 3, WAYPOINTS_MAX 17. The values are issue
# 23's: no more code than before the house (27,741 / 31,731 B of firmware library code at -Os /
# -O2), a step within 640 B of stack with the math library counted, 7.5 KiB of state.
set(AUVMPC_M4_SIZE_BUILD_TYPES "RelWithDebInfo;MinSizeRel" CACHE STRING
    "Further build types of the size report (RelWithDebInfo: -O2, MinSizeRel: -Os)")
set(AUVMPC_M4_FLASH_BUDGET_O2 31731 CACHE STRING "Linked library code at -O2, bytes")
set(AUVMPC_M4_FLASH_BUDGET_OS 27741 CACHE STRING "Linked library code at -Os, bytes")
set(AUVMPC_M4_STACK_BUDGET 640 CACHE STRING "Stack of one auvmpc_autopilot_step, bytes")
set(AUVMPC_M4_RAM_BUDGET 7680 CACHE STRING
    "sizeof(auvmpc_autopilot) with N_MAX 25, KMAX_MAX 3, WAYPOINTS_MAX 17, bytes")
set(AUVMPC_M4_DRIVER ${PROJECT_SOURCE_DIR}/embedded/run_m4.cmake)

# ---- host programs --------------------------------------------------------------------------
foreach(real double float)
  if(real IN_LIST AUVMPC_REALS)
    add_executable(auvmpc_sizes_${real} ${PROJECT_SOURCE_DIR}/embedded/sizes.c)
    auvmpc_apply_c_settings(auvmpc_sizes_${real})
    target_compile_definitions(auvmpc_sizes_${real} PRIVATE AUVMPC_SIZES_MAIN=1)
    target_link_libraries(auvmpc_sizes_${real} PRIVATE auvmpc_${real})
  endif()
endforeach()
if("double" IN_LIST AUVMPC_REALS)
  add_executable(auvmpc_ranges ${PROJECT_SOURCE_DIR}/embedded/ranges.c)
  auvmpc_apply_c_settings(auvmpc_ranges)
  target_link_libraries(auvmpc_ranges PRIVATE auvmpc_double auvmpc_data)
endif()

# ---- the cross toolchain and the emulator ---------------------------------------------------
find_program(AUVMPC_ARM_GCC arm-none-eabi-gcc)
find_program(AUVMPC_QEMU_ARM qemu-system-arm)
if(NOT Python3_Interpreter_FOUND)
  find_package(Python3 COMPONENTS Interpreter QUIET)
endif()
set(auvmpc_m4_missing "")
if(NOT AUVMPC_ARM_GCC)
  list(APPEND auvmpc_m4_missing "arm-none-eabi-gcc (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi)")
endif()
if(NOT AUVMPC_QEMU_ARM)
  list(APPEND auvmpc_m4_missing "qemu-system-arm")
endif()
if(NOT Python3_Interpreter_FOUND)
  list(APPEND auvmpc_m4_missing "python3")
endif()

if(AUVMPC_ARM_GCC)
  get_filename_component(arm_dir ${AUVMPC_ARM_GCC} DIRECTORY)
  set(AUVMPC_ARM_PREFIX ${arm_dir}/arm-none-eabi-)
  set(AUVMPC_M4_COMMON_ARGS
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DTOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchain-arm-none-eabi.cmake
    -DARM_PREFIX=${AUVMPC_ARM_PREFIX}
    -DBUILD_TYPE=${AUVMPC_M4_BUILD_TYPE}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DPYTHON=${Python3_EXECUTABLE}
    -DQEMU=${AUVMPC_QEMU_ARM}
    -DTIMEOUT=${AUVMPC_M4_TIMEOUT})
  set(AUVMPC_M4_WORK_DIR ${PROJECT_BINARY_DIR}/embedded/m4-${AUVMPC_M4_BUILD_TYPE})

  set(size_depends "")
  foreach(real float double)
    if(TARGET auvmpc_sizes_${real})
      list(APPEND size_depends auvmpc_sizes_${real})
      set(host_sizes_${real} $<TARGET_FILE:auvmpc_sizes_${real}>)
    else()
      set(host_sizes_${real} "")
    endif()
  endforeach()
  string(REPLACE ";" "," size_types "${AUVMPC_M4_SIZE_BUILD_TYPES}")
  add_custom_target(auvmpc_size_report
    COMMAND ${CMAKE_COMMAND} -DMODE=size ${AUVMPC_M4_COMMON_ARGS}
            -DWORK_DIR=${AUVMPC_M4_WORK_DIR} -DSIZE_BUILD_TYPES_TEXT=${size_types}
            -DFLASH_BUDGET_RelWithDebInfo=${AUVMPC_M4_FLASH_BUDGET_O2}
            -DFLASH_BUDGET_MinSizeRel=${AUVMPC_M4_FLASH_BUDGET_OS}
            -DSTACK_BUDGET=${AUVMPC_M4_STACK_BUDGET} -DRAM_BUDGET=${AUVMPC_M4_RAM_BUDGET}
            -DHOST_SIZES_FLOAT=${host_sizes_float} -DHOST_SIZES_DOUBLE=${host_sizes_double}
            -P ${AUVMPC_M4_DRIVER}
    DEPENDS ${size_depends}
    COMMENT "auvmpc size and memory report on the Cortex-M4F (${AUVMPC_M4_BUILD_TYPE}, ${size_types})"
    USES_TERMINAL VERBATIM)
endif()

if(auvmpc_m4_missing)
  list(JOIN auvmpc_m4_missing ", " auvmpc_m4_missing_text)
  message(STATUS "auvmpc: embedded M4 checks skipped (embedded.m4_mission, embedded.m4_bitexact,"
                 " auvmpc_m4_insn_bench): not found: ${auvmpc_m4_missing_text}")
  return()
endif()

# ---- the instruction-count benchmark (QEMU plugin, host shared object) ----------------------
add_library(auvmpc_qemu_insn MODULE EXCLUDE_FROM_ALL
            ${PROJECT_SOURCE_DIR}/embedded/qemu_insn_plugin.c)
auvmpc_apply_c_settings(auvmpc_qemu_insn)
set_target_properties(auvmpc_qemu_insn PROPERTIES C_VISIBILITY_PRESET hidden PREFIX "lib")
add_custom_target(auvmpc_m4_insn_bench
  COMMAND ${CMAKE_COMMAND} -DMODE=bench ${AUVMPC_M4_COMMON_ARGS}
          -DWORK_DIR=${AUVMPC_M4_WORK_DIR} -DPLUGIN=$<TARGET_FILE:auvmpc_qemu_insn>
          -P ${AUVMPC_M4_DRIVER}
  DEPENDS auvmpc_qemu_insn
  COMMENT "M4 instructions per control update (QEMU, ${AUVMPC_M4_BUILD_TYPE})"
  USES_TERMINAL VERBATIM)

# ---- the parity tests -------------------------------------------------------------------------
if(NOT AUVMPC_BUILD_TESTS OR NOT "float" IN_LIST AUVMPC_REALS)
  return()
endif()
add_executable(auvmpc_m4_mission_host ${PROJECT_SOURCE_DIR}/embedded/m4_mission.c)
auvmpc_apply_c_settings(auvmpc_m4_mission_host)
target_link_libraries(auvmpc_m4_mission_host PRIVATE auvmpc_float auvmpc_data)

# The bit-exact twin: a float library of its own with the parity math hooks.
set(parity_header ${PROJECT_SOURCE_DIR}/embedded/parity_math.h)
auvmpc_add_library(auvmpc_float_parity_math float STATIC "${AUVMPC_CORE_SOURCES}")
target_compile_options(auvmpc_float_parity_math PUBLIC -include ${parity_header})
add_executable(auvmpc_m4_mission_host_bitexact ${PROJECT_SOURCE_DIR}/embedded/m4_mission.c)
auvmpc_apply_c_settings(auvmpc_m4_mission_host_bitexact)
target_link_libraries(auvmpc_m4_mission_host_bitexact PRIVATE auvmpc_float_parity_math
                      auvmpc_data)

add_test(NAME embedded.m4_mission
  COMMAND ${CMAKE_COMMAND} -DMODE=parity ${AUVMPC_M4_COMMON_ARGS}
          -DWORK_DIR=${AUVMPC_M4_WORK_DIR}
          -DHOST_TWIN=$<TARGET_FILE:auvmpc_m4_mission_host> -DEXACT=OFF
          -P ${AUVMPC_M4_DRIVER})
add_test(NAME embedded.m4_bitexact
  COMMAND ${CMAKE_COMMAND} -DMODE=parity ${AUVMPC_M4_COMMON_ARGS}
          -DWORK_DIR=${AUVMPC_M4_WORK_DIR}-parity-math -DPARITY_MATH=ON
          -DHOST_TWIN=$<TARGET_FILE:auvmpc_m4_mission_host_bitexact> -DEXACT=ON
          -P ${AUVMPC_M4_DRIVER})
set_tests_properties(embedded.m4_mission embedded.m4_bitexact PROPERTIES
  LABELS "embedded;float" TIMEOUT 900)
