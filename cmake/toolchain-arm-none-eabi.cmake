# CMake toolchain file: bare-metal Arm Cortex-M4F with the GNU Arm Embedded toolchain
# (Debian: gcc-arm-none-eabi, libnewlib-arm-none-eabi).
#
#   cmake -S . -B build-m4 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake \
#         -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-m4          # build-m4/libauvmpc_float.a
#
# A cross build turns the host-only parts of the project off by default (Python libraries,
# tests, benchmarks, simulator) and picks AUVMPC_REAL=float; ctest build.arm_toolchain (host
# build) runs these two commands (plus CMAKE_EXPORT_COMPILE_COMMANDS, to check for -fPIC).
#
# Optional cache variables:
#   AUVMPC_ARM_TOOLCHAIN_PREFIX  prefix of the tools, default "arm-none-eabi-" (may hold a path)
#   AUVMPC_ARM_CPU_FLAGS         target flags, default Cortex-M4 with the single-precision FPU
#
# Compiler checks only compile a static library (no linker script is needed to configure), and
# nothing uses try_run, so configuring needs no emulator.
#
# The file also names itself as CMAKE_USER_MAKE_RULES_OVERRIDE, which CMake includes after the
# compiler's defaults are loaded (the block at the end), to keep the target flags in front of a
# CMAKE_C_FLAGS given on the command line. The firmware library is not position-independent
# (only the host's shared libraries set POSITION_INDEPENDENT_CODE), so no PIC flag is cleared.

if(NOT CMAKE_C_COMPILER_LOADED AND NOT CMAKE_ASM_COMPILER_LOADED)
  # Included as the toolchain file (before any compiler is known).
  set(CMAKE_SYSTEM_NAME Generic)
  set(CMAKE_SYSTEM_PROCESSOR arm)

  set(AUVMPC_ARM_TOOLCHAIN_PREFIX "arm-none-eabi-" CACHE STRING "Prefix of the Arm GNU tools")
  set(AUVMPC_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
      CACHE STRING "Target flags of the Arm build")
  # Forward the two settings to the compiler checks' own projects.
  list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES
       AUVMPC_ARM_TOOLCHAIN_PREFIX AUVMPC_ARM_CPU_FLAGS)

  set(CMAKE_C_COMPILER ${AUVMPC_ARM_TOOLCHAIN_PREFIX}gcc)
  set(CMAKE_ASM_COMPILER ${AUVMPC_ARM_TOOLCHAIN_PREFIX}gcc)
  set(CMAKE_CXX_COMPILER ${AUVMPC_ARM_TOOLCHAIN_PREFIX}g++)
  set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

  set(CMAKE_C_FLAGS_INIT "${AUVMPC_ARM_CPU_FLAGS} -ffunction-sections -fdata-sections")
  set(CMAKE_ASM_FLAGS_INIT "${AUVMPC_ARM_CPU_FLAGS}")
  set(CMAKE_EXE_LINKER_FLAGS_INIT "${AUVMPC_ARM_CPU_FLAGS} -Wl,--gc-sections")

  # Libraries and headers come from the toolchain's sysroot only, programs from the host.
  set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
  set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

  set(CMAKE_USER_MAKE_RULES_OVERRIDE ${CMAKE_CURRENT_LIST_FILE})
else()
  # Included as CMAKE_USER_MAKE_RULES_OVERRIDE, after the compiler's defaults.
  # A CMAKE_C_FLAGS given on the command line replaces CMAKE_C_FLAGS_INIT: keep the target
  # flags in front of it then (a soft-float build would silently link __aeabi_f* helpers).
  foreach(var CMAKE_C_FLAGS CMAKE_ASM_FLAGS CMAKE_EXE_LINKER_FLAGS)
    if(DEFINED ${var} AND NOT "${${var}}" MATCHES "-mcpu=")
      set(${var} "${AUVMPC_ARM_CPU_FLAGS} ${${var}}")
    endif()
  endforeach()
endif()
