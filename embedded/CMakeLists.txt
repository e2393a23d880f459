# The auvmpc test image for a Cortex-M4F (QEMU mps2-an386): the firmware library in float, the
# C-AUV#4 plant and a segment of the Table 2 mission in closed loop (m4_mission.c), reset code
# (startup_m4.c), linker script (mps2_an386.ld), newlib with semihosting for output and the exit
# status. A separate CMake project, configured with the cross toolchain:
#
#   cmake -S embedded -B build-m4-image -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake \
#         -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-m4-image
#   qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
#         -kernel build-m4-image/auvmpc_m4_mission.elf
#
# Configured without the toolchain file it builds the same program for the host instead.
# The ctest embedded.m4_mission (cmake/auvmpc_embedded.cmake) drives all of this.
#
# Targets: auvmpc_m4_mission (.elf on the M4), auvmpc_m4_sizes (object whose symbol sizes are
# the sizeof of every workspace struct, read with nm -S), and the library itself,
# auvmpc_<AUVMPC_REAL> (auvmpc_float: <build>/auvmpc/libauvmpc_float.a), built with
# -fstack-usage -fcallgraph-info=su for the stack analysis.
cmake_minimum_required(VERSION 3.19)
project(auvmpc_embedded LANGUAGES C)

get_filename_component(AUVMPC_DEFAULT_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/.. ABSOLUTE)
set(AUVMPC_SOURCE_DIR ${AUVMPC_DEFAULT_SOURCE_DIR} CACHE PATH "auvmpc source tree")
set(AUVMPC_REAL float CACHE STRING "Real type of auvmpc in the image")
set(M4_MISSION_SECONDS 520 CACHE STRING "Simulated seconds of the Table 2 segment")

# ON: every transcendental function of the library is the double libm one rounded to float
# (parity_math.h, force-included everywhere), for the bit-exact comparison with the host.
option(AUVMPC_IMAGE_PARITY_MATH "Use parity_math.h (bit-exact check; not for firmware)" OFF)
if(AUVMPC_IMAGE_PARITY_MATH)
  add_compile_options(-include ${CMAKE_CURRENT_SOURCE_DIR}/parity_math.h)
endif()

# The firmware's sine and cosine: the library's bounded-stack ones (csrc/core/trig.c), also
# when this project is configured for the host. parity_math.h still replaces them (it defines
# the hooks before config.h does).
set(AUVMPC_BOUNDED_TRIG ON CACHE BOOL "Sine and cosine hooks: the library's auvmpc_sin/cos")

# Our own image: keep the project's -Werror (auvmpc turns it off by default when it is a
# subdirectory, so as not to force it on a firmware project).
set(AUVMPC_WERROR ON CACHE BOOL "Treat warnings as errors")
# Only the targets the image needs are built (the host simulator in the same tree is not).
add_subdirectory(${AUVMPC_SOURCE_DIR} auvmpc EXCLUDE_FROM_ALL)
# The project's warning set (AUVMPC_WARNING_FLAGS, -Werror unless AUVMPC_WERROR is OFF) for the
# image's own sources too: the variable lives in the subdirectory's scope, so read it again.
include(${AUVMPC_SOURCE_DIR}/cmake/auvmpc_variants.cmake)

if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  # Stack usage per function (.su) and the call graph with it (.ci, GCC >= 10), next to the
  # objects, for `m4_report.py stack`.
  target_compile_options(auvmpc_${AUVMPC_REAL} PRIVATE -fstack-usage -fcallgraph-info=su)
endif()

# arm-none-eabi-gcc uses short enums (AAPCS bare-metal ABI), so a cast of an auvmpc_status to
# int has the range of an unsigned char and `(int)status < 0` in csrc/core/status.c trips
# -Wtype-limits under -Werror. Until status.c is changed, silence that one warning in that one
# file; the check retires itself when the pattern is gone.
file(READ ${AUVMPC_SOURCE_DIR}/csrc/core/status.c auvmpc_status_c)
string(FIND "${auvmpc_status_c}" "(int)status < 0" auvmpc_status_at)
if(NOT auvmpc_status_at EQUAL -1 AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${AUVMPC_SOURCE_DIR}/csrc/core/status.c
    DIRECTORY ${AUVMPC_SOURCE_DIR} PROPERTIES COMPILE_OPTIONS -Wno-type-limits)
  message(STATUS "auvmpc image: -Wno-type-limits on csrc/core/status.c (short enums: see embedded/CMakeLists.txt)")
endif()

add_executable(auvmpc_m4_mission m4_mission.c)
auvmpc_apply_c_settings(auvmpc_m4_mission)
target_link_libraries(auvmpc_m4_mission PRIVATE auvmpc auvmpc_data)
target_compile_definitions(auvmpc_m4_mission PRIVATE M4_MISSION_SECONDS=${M4_MISSION_SECONDS})

# sizeof of every workspace struct as the size of a symbol (nm -S), readable without running.
add_library(auvmpc_m4_sizes OBJECT sizes.c)
auvmpc_apply_c_settings(auvmpc_m4_sizes)
target_link_libraries(auvmpc_m4_sizes PRIVATE auvmpc)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(ld_script ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
  target_sources(auvmpc_m4_mission PRIVATE startup_m4.c)
  target_compile_definitions(auvmpc_m4_mission PRIVATE AUVMPC_M4_IMAGE=1)
  set_target_properties(auvmpc_m4_mission PROPERTIES SUFFIX .elf LINK_DEPENDS ${ld_script})
  target_link_options(auvmpc_m4_mission PRIVATE
    -nostartfiles --specs=nano.specs --specs=rdimon.specs -T${ld_script}
    -Wl,--gc-sections -Wl,-Map=$<TARGET_FILE_DIR:auvmpc_m4_mission>/auvmpc_m4_mission.map)
endif()
