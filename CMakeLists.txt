# auvmpc: NMPC (C/GMRES) waypoint autopilot with arrival times for AUVs, in C99.
#
# Targets
#   auvmpc (alias auvmpc::auvmpc)  static library for firmware, real type AUVMPC_REAL
#   auvmpc_sim                     host-side plant + closed-loop mission runner (not for firmware)
#   auvmpc_<other real>            the other real type, when AUVMPC_ALL_REAL_TYPES (tests)
#   auvmpc_py_double/_float        shared libraries loaded by the Python harness (pyharness)
cmake_minimum_required(VERSION 3.19) # string(JSON) for the generated parameter header
project(auvmpc VERSION 0.1.0 LANGUAGES C)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(AUVMPC_TOP_LEVEL ON)
else()
  set(AUVMPC_TOP_LEVEL OFF)
endif()

set(AUVMPC_REAL "double" CACHE STRING "Real type of the auvmpc target: double or float")
set_property(CACHE AUVMPC_REAL PROPERTY STRINGS double float)
if(NOT AUVMPC_REAL MATCHES "^(double|float)$")
  message(FATAL_ERROR "AUVMPC_REAL must be double or float, not '${AUVMPC_REAL}'")
endif()
option(AUVMPC_ALL_REAL_TYPES "Also build the other real type (for tests)" ${AUVMPC_TOP_LEVEL})
option(AUVMPC_BUILD_PYTHON "Build the shared libraries of the Python harness" ${AUVMPC_TOP_LEVEL})
option(AUVMPC_BUILD_TESTS "Build and register the C and Python tests" ${AUVMPC_TOP_LEVEL})
option(AUVMPC_BUILD_BENCH "Build the benchmark programs" ${AUVMPC_TOP_LEVEL})
option(AUVMPC_WERROR "Treat warnings as errors" ON)

include(cmake/auvmpc_variants.cmake)
include(cmake/auvmpc_robustness.cmake OPTIONAL)

# The firmware library: everything but the simulator.
file(GLOB AUVMPC_ALL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/csrc/*.c)
set(AUVMPC_SIM_SOURCES ${PROJECT_SOURCE_DIR}/csrc/sim.c ${PROJECT_SOURCE_DIR}/csrc/sim_world.c)
set(AUVMPC_CORE_SOURCES ${AUVMPC_ALL_SOURCES})
list(REMOVE_ITEM AUVMPC_CORE_SOURCES ${AUVMPC_SIM_SOURCES})

auvmpc_add_library(auvmpc ${AUVMPC_REAL} STATIC "${AUVMPC_CORE_SOURCES}")
add_library(auvmpc::auvmpc ALIAS auvmpc)
set(AUVMPC_REALS ${AUVMPC_REAL})
if(AUVMPC_ALL_REAL_TYPES)
  foreach(real double float)
    if(NOT real STREQUAL AUVMPC_REAL)
      auvmpc_add_library(auvmpc_${real} ${real} STATIC "${AUVMPC_CORE_SOURCES}")
      list(APPEND AUVMPC_REALS ${real})
    endif()
  endforeach()
endif()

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
if(EXISTS ${PROJECT_SOURCE_DIR}/csrc/sim.c AND NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
  foreach(real ${AUVMPC_REALS})
    auvmpc_library_for(${real} core)
    auvmpc_sim_library_for(${real} sim)
    auvmpc_add_library(${sim} ${real} STATIC "${AUVMPC_SIM_SOURCES}")
    target_link_libraries(${sim} PUBLIC ${core})
  endforeach()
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

if(AUVMPC_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

include(cmake/auvmpc_embedded.cmake OPTIONAL)

if(EXISTS ${PROJECT_SOURCE_DIR}/cmake/auvmpc_install.cmake)
  include(cmake/auvmpc_install.cmake)
endif()
