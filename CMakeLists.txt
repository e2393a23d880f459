# auvmpc: NMPC (C/GMRES) waypoint autopilot with arrival times for AUVs, in C99.
#
# Targets (fixed names; AUVMPC_REAL only picks which variant the plain names mean)
#   auvmpc_double, auvmpc_float   static firmware libraries, one per real type: AUVMPC_REAL's is
#                                 always built, the other one too when AUVMPC_ALL_REAL_TYPES
#   auvmpc (alias auvmpc::auvmpc) INTERFACE library linking auvmpc_<AUVMPC_REAL>
#   auvmpc_sim_double, _float     host-side plant + closed-loop mission runner (not for firmware)
#   auvmpc_sim (auvmpc::sim)      INTERFACE library linking auvmpc_sim_<AUVMPC_REAL>
#   auvmpc_data (auvmpc::data)    generated headers of the shipped vehicle and the Table 2 mission
#   auvmpc_py_double/_float       shared libraries loaded by the Python harness (pyharness), with
#                                 their cffi declarations and auvmpc_constants_<real>.json
#
# The real type and the compile-time sizes (AUVMPC_N_MAX, ...) are recorded in the generated
# header <build>/generated/config-<real>/auvmpc/build_config.h, installed with the headers.
cmake_minimum_required(VERSION 3.19) # string(JSON) for the generated parameter header
# The one source of the version: pyproject.toml reads it from here (scikit-build-core's regex
# provider), pyharness --version too in a checkout, build_config.h records it as
# AUVMPC_BUILD_VERSION, and ctest build.version checks that CHANGELOG.md's newest release
# heading carries it.
project(auvmpc VERSION 0.4.0 LANGUAGES C)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(AUVMPC_TOP_LEVEL ON)
else()
  set(AUVMPC_TOP_LEVEL OFF)
endif()
# Host-only parts (Python libraries, tests, benchmarks, the embedded and robustness checks) are
# on by default in a top-level host build only: a cross build (CMAKE_CROSSCOMPILING, e.g. with
# cmake/toolchain-arm-none-eabi.cmake) makes the firmware library and nothing else.
if(AUVMPC_TOP_LEVEL AND NOT CMAKE_CROSSCOMPILING)
  set(AUVMPC_HOST_DEFAULT ON)
else()
  set(AUVMPC_HOST_DEFAULT OFF)
endif()
if(CMAKE_CROSSCOMPILING)
  set(AUVMPC_REAL_DEFAULT float)   # the microcontroller's FPU is single precision
else()
  set(AUVMPC_REAL_DEFAULT double)
endif()

set(AUVMPC_REAL ${AUVMPC_REAL_DEFAULT} CACHE STRING
    "Real type of the auvmpc target: double or float")
set_property(CACHE AUVMPC_REAL PROPERTY STRINGS double float)
if(NOT AUVMPC_REAL MATCHES "^(double|float)$")
  message(FATAL_ERROR "AUVMPC_REAL must be double or float, not '${AUVMPC_REAL}'")
endif()
option(AUVMPC_ALL_REAL_TYPES "Also build the other real type (for tests)" ${AUVMPC_HOST_DEFAULT})
option(AUVMPC_BUILD_PYTHON "Build the shared libraries of the Python harness" ${AUVMPC_HOST_DEFAULT})
option(AUVMPC_BUILD_TESTS "Build and register the C and Python tests" ${AUVMPC_HOST_DEFAULT})
option(AUVMPC_BUILD_BENCH "Build the benchmark programs" ${AUVMPC_HOST_DEFAULT})
# -Werror is this project's own discipline, not something to force on a parent project (or on
# an unfamiliar compiler of one): ON only when auvmpc is the top-level project.
option(AUVMPC_WERROR "Treat warnings as errors" ${AUVMPC_TOP_LEVEL})

# ---- compile-time sizes -----------------------------------------------------------------------
# They set the sizes of the workspace structs, so the library and everything compiled against
# it must agree: CMake writes them into auvmpc/build_config.h, which config.h always includes,
# and which refuses a conflicting -D with #error.
set(AUVMPC_N_MAX 32 CACHE STRING "Largest number of horizon steps N a solver workspace holds")
set(AUVMPC_KMAX_MAX 8 CACHE STRING "Largest number of GMRES iterations kmax per update")
set(AUVMPC_WAYPOINTS_MAX 64 CACHE STRING "Largest number of waypoints an autopilot holds")
set(AUVMPC_SCHEDULE_RK4_STEPS_MAX 64 CACHE STRING
    "Largest number of RK4 steps of one scheduler surge simulation")
set(AUVMPC_SCHEDULE_BISECTIONS_MAX 48 CACHE STRING
    "Largest number of thrust bisection iterations of one scheduler plan")
set(AUVMPC_SIZE_OPTIONS AUVMPC_N_MAX AUVMPC_KMAX_MAX AUVMPC_WAYPOINTS_MAX
    AUVMPC_SCHEDULE_RK4_STEPS_MAX AUVMPC_SCHEDULE_BISECTIONS_MAX)
foreach(size ${AUVMPC_SIZE_OPTIONS})
  if(NOT ${size} MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "${size} must be a positive integer, not '${${size}}'")
  endif()
endforeach()
if(AUVMPC_WAYPOINTS_MAX LESS 2)
  message(FATAL_ERROR "AUVMPC_WAYPOINTS_MAX must be >= 2, not ${AUVMPC_WAYPOINTS_MAX}")
endif()
# The sine and cosine hooks of config.h: the library's own auvmpc_sin/auvmpc_cos
# (csrc/core/trig.c: within 1 ulp of float, a few dozen bytes of stack) or libm's. ON for a
# cross build: newlib's sinf/cosf reach 480 B of stack through their large-argument reduction,
# most of the step's stack bound on a Cortex-M4F. OFF on a host, where glibc's are as good and
# the goldens and sample hashes are pinned to them. Recorded in auvmpc/build_config.h.
if(CMAKE_CROSSCOMPILING)
  set(AUVMPC_BOUNDED_TRIG_DEFAULT ON)
else()
  set(AUVMPC_BOUNDED_TRIG_DEFAULT OFF)
endif()
option(AUVMPC_BOUNDED_TRIG "Sine and cosine hooks: the library's bounded-stack auvmpc_sin/cos"
       ${AUVMPC_BOUNDED_TRIG_DEFAULT})
if(AUVMPC_BOUNDED_TRIG)
  set(AUVMPC_BOUNDED_TRIG_VALUE 1)
else()
  set(AUVMPC_BOUNDED_TRIG_VALUE 0)
endif()
# One build_config.h per real type (both: the Python harness builds both), which also records
# the real type and the version: <build>/generated/config-<real>/auvmpc/build_config.h, first on
# the include path of that real type's targets (auvmpc_use_headers), installed next to config.h
# for AUVMPC_REAL. A file of the former single location would be installed with the data
# headers and shadow nothing but confuse: removed.
file(REMOVE ${PROJECT_BINARY_DIR}/generated/auvmpc/build_config.h)
foreach(real double float)
  set(AUVMPC_BUILD_REAL ${real})
  if(real STREQUAL "float")
    set(AUVMPC_BUILD_USE_FLOAT 1)
    set(AUVMPC_OTHER_REAL double)
  else()
    set(AUVMPC_BUILD_USE_FLOAT 0)
    set(AUVMPC_OTHER_REAL float)
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/cmake/build_config.h.in
                 ${PROJECT_BINARY_DIR}/generated/config-${real}/auvmpc/build_config.h @ONLY)
endforeach()

include(cmake/auvmpc_variants.cmake)
include(cmake/auvmpc_robustness.cmake)

# The firmware library: everything but the simulator.
# One folder per module (csrc/<module>/, docs/LAYOUT.md); sim/ is the host-side simulator.
set(AUVMPC_FIRMWARE_MODULES core model solver guidance navigation schedule autopilot)
set(AUVMPC_CORE_SOURCES "")
foreach(module ${AUVMPC_FIRMWARE_MODULES})
  file(GLOB module_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/csrc/${module}/*.c)
  list(APPEND AUVMPC_CORE_SOURCES ${module_sources})
endforeach()
file(GLOB AUVMPC_SIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/csrc/sim/*.c)
set(AUVMPC_ALL_SOURCES ${AUVMPC_CORE_SOURCES} ${AUVMPC_SIM_SOURCES})

# The real types built, AUVMPC_REAL first.
set(AUVMPC_REALS ${AUVMPC_REAL})
if(AUVMPC_ALL_REAL_TYPES)
  foreach(real double float)
    if(NOT real STREQUAL AUVMPC_REAL)
      list(APPEND AUVMPC_REALS ${real})
    endif()
  endforeach()
endif()

foreach(real ${AUVMPC_REALS})
  auvmpc_add_library(auvmpc_${real} ${real} STATIC "${AUVMPC_CORE_SOURCES}")
  add_library(auvmpc::auvmpc_${real} ALIAS auvmpc_${real})
endforeach()
add_library(auvmpc INTERFACE)
target_link_libraries(auvmpc INTERFACE auvmpc_${AUVMPC_REAL})
add_library(auvmpc::auvmpc ALIAS auvmpc)

# Parameters of the shipped vehicle as a C initializer, generated from the JSON file so the data
# has one source.
auvmpc_generate_params_header(${PROJECT_SOURCE_DIR}/data/c_auv4_surrogate.json
                              ${PROJECT_BINARY_DIR}/generated/auvmpc/c_auv4_surrogate.h
                              AUVMPC_C_AUV4_SURROGATE)
auvmpc_generate_mission_header(${PROJECT_SOURCE_DIR}/data/c_auv4_table2.json
                               ${PROJECT_BINARY_DIR}/generated/auvmpc/c_auv4_table2.h
                               AUVMPC_C_AUV4_TABLE2)
add_library(auvmpc_data INTERFACE)
target_include_directories(auvmpc_data INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated> $<INSTALL_INTERFACE:include>)

# The simulator is host-side (POSIX clock): not built for a bare-metal cross target.
if(AUVMPC_SIM_SOURCES AND NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
  foreach(real ${AUVMPC_REALS})
    auvmpc_add_library(auvmpc_sim_${real} ${real} STATIC "${AUVMPC_SIM_SOURCES}")
    target_link_libraries(auvmpc_sim_${real} PUBLIC auvmpc_${real})
    add_library(auvmpc::sim_${real} ALIAS auvmpc_sim_${real})
  endforeach()
  add_library(auvmpc_sim INTERFACE)
  target_link_libraries(auvmpc_sim INTERFACE auvmpc_sim_${AUVMPC_REAL})
  add_library(auvmpc::sim ALIAS auvmpc_sim)
endif()

if(AUVMPC_BUILD_PYTHON)
  foreach(real double float)
    auvmpc_add_python_library(${real} "${AUVMPC_ALL_SOURCES}")
  endforeach()
endif()

if(AUVMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(AUVMPC_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/auvmpc_embedded.cmake)
include(cmake/auvmpc_install.cmake)
include(cmake/auvmpc_python_package.cmake)   # the wheel's files (scikit-build-core only)
# The examples are built with the tests and run by ctest (example.*); after the install rules,
# whose AUVMPC_INSTALL example.find_package needs.
if(AUVMPC_BUILD_TESTS)
  add_subdirectory(examples)
endif()

# Last, when every target exists: the sanitizer/coverage instrumentation of the libraries and
# test programs, and the tool-driven tests (sanitize.*, valgrind.*, fuzz.*, static.*).
auvmpc_robustness_register()

