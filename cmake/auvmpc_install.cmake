# Packaging of auvmpc, included at the end of the top-level CMakeLists.txt.
#
# A firmware project uses the library in one of two ways:
#   add_subdirectory(path/to/auvmpc)              # the aliases below
#   find_package(auvmpc 0.4 CONFIG REQUIRED)      # after `cmake --install <build> --prefix <p>`
# and then links auvmpc::auvmpc (plus auvmpc::data for the shipped vehicle's parameter header,
# auvmpc::sim for the host-side simulator). The library's include directory, its
# AUVMPC_USE_FLOAT definition and AUVMPC_HAVE_BUILD_CONFIG=1 travel with the target either way,
# and the generated auvmpc/build_config.h (which config.h always includes) records the real
# type and the sizes, so a consumer always compiles against the real type and the sizes the
# library was built with, and one that compiles against the installed headers without CMake
# (a Makefile, an IDE: examples/README.md) gets them from the headers alone.
#
# Installed: the firmware library of AUVMPC_REAL (auvmpc_<real>, lib/libauvmpc_<real>.a, as
# auvmpc::auvmpc_<real>) and the INTERFACE target auvmpc::auvmpc that links it; the simulator
# (auvmpc_sim_<real> as auvmpc::sim_<real>, and auvmpc::sim) if it is built; the public headers,
# the generated parameter headers and AUVMPC_REAL's build_config.h into <prefix>/include/auvmpc/
# (not the source tree's stand-in of that name); the package
# files into <prefix>/<libdir>/cmake/auvmpc/. The other real type's library and the Python
# harness's shared libraries are build-tree artefacts and are not installed.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- names of the exported targets (the same names are aliases for add_subdirectory) -------
set_target_properties(auvmpc PROPERTIES EXPORT_NAME auvmpc)
set_target_properties(auvmpc_${AUVMPC_REAL} PROPERTIES EXPORT_NAME auvmpc_${AUVMPC_REAL})
set_target_properties(auvmpc_data PROPERTIES EXPORT_NAME data)
add_library(auvmpc::data ALIAS auvmpc_data)
set(AUVMPC_INSTALL_TARGETS auvmpc auvmpc_${AUVMPC_REAL} auvmpc_data)
if(TARGET auvmpc_sim)
  set_target_properties(auvmpc_sim PROPERTIES EXPORT_NAME sim)
  set_target_properties(auvmpc_sim_${AUVMPC_REAL} PROPERTIES EXPORT_NAME sim_${AUVMPC_REAL})
  list(APPEND AUVMPC_INSTALL_TARGETS auvmpc_sim auvmpc_sim_${AUVMPC_REAL})
endif()

# A parent project that vendors auvmpc with add_subdirectory() usually installs its own
# firmware image, not this library; it can still ask for the rules with -DAUVMPC_INSTALL=ON.
option(AUVMPC_INSTALL "Generate the install rules and the CMake package of auvmpc"
       ${AUVMPC_TOP_LEVEL})

if(AUVMPC_INSTALL)
  set(AUVMPC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/auvmpc)

  install(TARGETS ${AUVMPC_INSTALL_TARGETS} EXPORT auvmpcTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The directories are copied at install time, so a new header needs no edit here.
  # build_config.h: the generated one of AUVMPC_REAL (the real type, the sizes, the version),
  # never the source tree's stand-in. config.h includes it always, so the installed headers
  # alone give a consumer the library's real type and sizes, with or without CMake.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/auvmpc
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h"
    PATTERN "build_config.h" EXCLUDE)
  install(DIRECTORY ${PROJECT_BINARY_DIR}/generated/auvmpc
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  install(FILES ${PROJECT_BINARY_DIR}/generated/config-${AUVMPC_REAL}/auvmpc/build_config.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/auvmpc)

  install(EXPORT auvmpcTargets NAMESPACE auvmpc:: FILE auvmpcTargets.cmake
    DESTINATION ${AUVMPC_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/auvmpcConfig.cmake.in
    ${PROJECT_BINARY_DIR}/auvmpcConfig.cmake
    INSTALL_DESTINATION ${AUVMPC_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/auvmpcConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/auvmpcConfig.cmake
                ${PROJECT_BINARY_DIR}/auvmpcConfigVersion.cmake
    DESTINATION ${AUVMPC_INSTALL_CMAKEDIR})
endif()

# ---- tests: a tiny consumer project, built against this tree both ways ----------------------
# Each test is one `cmake -P cmake/run_consumer_test.cmake` that configures, builds and runs
# tests/consumer in its own directory under <build>/consumer/. Between them the two ways cover
# both real types: find_package() uses the installed package (real type AUVMPC_REAL), and
# add_subdirectory() builds auvmpc afresh with the other real type and AUVMPC_N_MAX 25 (the
# option reaches the consumer's structs). consumer.size_mismatch compiles the consumer of the
# installed package with a conflicting -DAUVMPC_N_MAX, which must fail with build_config.h's
# #error.
if(AUVMPC_BUILD_TESTS AND AUVMPC_TOP_LEVEL)
  set(AUVMPC_CONSUMER_ROOT ${PROJECT_BINARY_DIR}/consumer)
  if(AUVMPC_REAL STREQUAL "double")
    set(AUVMPC_CONSUMER_SUBDIR_REAL float)
  else()
    set(AUVMPC_CONSUMER_SUBDIR_REAL double)
  endif()
  if(TARGET auvmpc_sim)
    set(AUVMPC_CONSUMER_WITH_SIM ON)
  else()
    set(AUVMPC_CONSUMER_WITH_SIM OFF)
  endif()
  set(AUVMPC_CONSUMER_DRIVER
    ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/consumer
    -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER} -DCONFIG=$<CONFIG>
    -DWITH_SIM=${AUVMPC_CONSUMER_WITH_SIM})

  add_test(NAME consumer.add_subdirectory
    COMMAND ${AUVMPC_CONSUMER_DRIVER} -DMODE=add_subdirectory
            -DREAL=${AUVMPC_CONSUMER_SUBDIR_REAL} -DN_MAX=25
            -DWORK_DIR=${AUVMPC_CONSUMER_ROOT}/add_subdirectory
            -P ${PROJECT_SOURCE_DIR}/cmake/run_consumer_test.cmake)
  set_tests_properties(consumer.add_subdirectory PROPERTIES
    LABELS "consumer;${AUVMPC_CONSUMER_SUBDIR_REAL}" TIMEOUT 120)

  if(AUVMPC_INSTALL)
    add_test(NAME consumer.install
      COMMAND ${AUVMPC_CONSUMER_DRIVER} -DMODE=install -DBINARY_DIR=${PROJECT_BINARY_DIR}
              -DPREFIX=${AUVMPC_CONSUMER_ROOT}/prefix -DN_MAX=${AUVMPC_N_MAX} -DREAL=${AUVMPC_REAL}
              -P ${PROJECT_SOURCE_DIR}/cmake/run_consumer_test.cmake)
    set_tests_properties(consumer.install PROPERTIES
      LABELS "consumer" TIMEOUT 60 FIXTURES_SETUP auvmpc_installed)
    add_test(NAME consumer.find_package
      COMMAND ${AUVMPC_CONSUMER_DRIVER} -DMODE=find_package -DREAL=${AUVMPC_REAL}
              -DN_MAX=${AUVMPC_N_MAX}
              -DPREFIX=${AUVMPC_CONSUMER_ROOT}/prefix -DVERSION=${PROJECT_VERSION}
              -DWORK_DIR=${AUVMPC_CONSUMER_ROOT}/find_package
              -P ${PROJECT_SOURCE_DIR}/cmake/run_consumer_test.cmake)
    set_tests_properties(consumer.find_package PROPERTIES
      LABELS "consumer;${AUVMPC_REAL}" TIMEOUT 120 FIXTURES_REQUIRED auvmpc_installed)
    math(EXPR conflicting "${AUVMPC_N_MAX} + 1")
    add_test(NAME consumer.size_mismatch
      COMMAND ${AUVMPC_CONSUMER_DRIVER} -DMODE=mismatch -DREAL=${AUVMPC_REAL}
              -DN_MAX=${AUVMPC_N_MAX} -DCONFLICTING_N_MAX=${conflicting}
              -DPREFIX=${AUVMPC_CONSUMER_ROOT}/prefix -DVERSION=${PROJECT_VERSION}
              -DWORK_DIR=${AUVMPC_CONSUMER_ROOT}/size_mismatch
              -P ${PROJECT_SOURCE_DIR}/cmake/run_consumer_test.cmake)
    set_tests_properties(consumer.size_mismatch PROPERTIES
      LABELS "consumer" TIMEOUT 120 FIXTURES_REQUIRED auvmpc_installed)

    # An installed float library, what a firmware team links (the Makefile tests of
    # examples/CMakeLists.txt use it): the install above when AUVMPC_REAL is float, else a
    # build of its own by the README's recipe (consumer.install_float).
    if(AUVMPC_REAL STREQUAL "float")
      set(AUVMPC_FLOAT_PREFIX ${AUVMPC_CONSUMER_ROOT}/prefix)
      set(AUVMPC_FLOAT_FIXTURE auvmpc_installed)
    else()
      set(AUVMPC_FLOAT_PREFIX ${AUVMPC_CONSUMER_ROOT}/prefix-float)
      set(AUVMPC_FLOAT_FIXTURE auvmpc_installed_float)
      add_test(NAME consumer.install_float
        COMMAND ${AUVMPC_CONSUMER_DRIVER} -DMODE=install_build -DREAL=float
                -DN_MAX=${AUVMPC_N_MAX} -DWORK_DIR=${AUVMPC_CONSUMER_ROOT}/build-float
                -DPREFIX=${AUVMPC_FLOAT_PREFIX}
                -P ${PROJECT_SOURCE_DIR}/cmake/run_consumer_test.cmake)
      set_tests_properties(consumer.install_float PROPERTIES
        LABELS "consumer;float" TIMEOUT 600 FIXTURES_SETUP auvmpc_installed_float)
    endif()
  endif()
endif()
