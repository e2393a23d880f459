# A minimal firmware-style project that uses auvmpc, either vendored with add_subdirectory() or
# installed and found with find_package(). Built and run by the consumer.* ctest tests
# (cmake/run_consumer_test.cmake); it doubles as a copyable example.
#
#   cmake -S tests/consumer -B /tmp/c -DAUVMPC_REAL=float                    # add_subdirectory
#   cmake -S tests/consumer -B /tmp/c -DCONSUMER_USE_FIND_PACKAGE=ON -DCMAKE_PREFIX_PATH=<prefix>
#
# CONSUMER_EXPECTED_N_MAX checks the size the program sees (and, with find_package, the
# package's auvmpc_N_MAX); CONSUMER_CONFLICTING_N_MAX compiles the program with that
# -DAUVMPC_N_MAX, which auvmpc/build_config.h must refuse with #error (the build fails).
cmake_minimum_required(VERSION 3.19)
project(auvmpc_consumer LANGUAGES C)

option(CONSUMER_USE_FIND_PACKAGE "Use an installed auvmpc (find_package) instead of add_subdirectory" OFF)
set(AUVMPC_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/../.. CACHE PATH "auvmpc source tree for add_subdirectory")
set(CONSUMER_AUVMPC_VERSION "" CACHE STRING "Version find_package asks for (empty: any)")
set(CONSUMER_EXPECTED_REAL "" CACHE STRING "Real type the program must see: double, float, or empty for no check")
option(CONSUMER_WITH_SIM "Also require and link auvmpc::sim" OFF)
set(CONSUMER_EXPECTED_N_MAX "" CACHE STRING "AUVMPC_N_MAX the program must see (empty: no check)")
set(CONSUMER_CONFLICTING_N_MAX "" CACHE STRING
    "Compile the program with this -DAUVMPC_N_MAX (a mismatch the build must refuse)")

if(CONSUMER_USE_FIND_PACKAGE)
  set(components "")
  if(CONSUMER_WITH_SIM)
    set(components COMPONENTS sim)
  endif()
  find_package(auvmpc ${CONSUMER_AUVMPC_VERSION} CONFIG REQUIRED ${components})
  message(STATUS "auvmpc ${auvmpc_VERSION} (${auvmpc_REAL}, N_MAX ${auvmpc_N_MAX}) from ${auvmpc_DIR}")
  if(CONSUMER_EXPECTED_N_MAX AND NOT auvmpc_N_MAX STREQUAL CONSUMER_EXPECTED_N_MAX)
    message(FATAL_ERROR "the package says auvmpc_N_MAX '${auvmpc_N_MAX}', expected "
                        "${CONSUMER_EXPECTED_N_MAX}")
  endif()
else()
  add_subdirectory(${AUVMPC_SOURCE_DIR} auvmpc)
endif()

add_executable(auvmpc_consumer main.c)
set_target_properties(auvmpc_consumer PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # A firmware build's usual strictness: the public headers must compile cleanly under it.
  target_compile_options(auvmpc_consumer PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror)
endif()
target_link_libraries(auvmpc_consumer PRIVATE auvmpc::auvmpc auvmpc::data)
if(CONSUMER_WITH_SIM)
  if(NOT TARGET auvmpc::sim)
    message(FATAL_ERROR "auvmpc::sim was required but auvmpc provides no such target")
  endif()
  target_link_libraries(auvmpc_consumer PRIVATE auvmpc::sim)
endif()
if(CONSUMER_EXPECTED_REAL)
  target_compile_definitions(auvmpc_consumer PRIVATE
    CONSUMER_EXPECTED_REAL="${CONSUMER_EXPECTED_REAL}")
endif()
if(CONSUMER_EXPECTED_N_MAX)
  target_compile_definitions(auvmpc_consumer PRIVATE
    CONSUMER_EXPECTED_N_MAX=${CONSUMER_EXPECTED_N_MAX})
endif()
if(CONSUMER_CONFLICTING_N_MAX)
  target_compile_definitions(auvmpc_consumer PRIVATE AUVMPC_N_MAX=${CONSUMER_CONFLICTING_N_MAX})
endif()
