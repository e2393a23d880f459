# The examples (examples/README.md), built with the tests and run by ctest:
#   example.firmware_loop   firmware/: a bare-metal control loop (static autopilot, started
#                           before the loop, stepped at 10 Hz from the navigation callback,
#                           every status handled) on a simulated board, flying Table 2
#   example.find_package    find_package/: a project of your own using the installed package
#                           (the install of consumer.install)
#   example.makefile        makefile/: the same kind of project with plain GNU make on the
#                           installed float library, nothing defined (the real type and the
#                           sizes come from the installed auvmpc/build_config.h); the recipe
#                           of examples/README.md must be that Makefile word for word
#   consumer.real_mismatch  that Makefile with -DAUVMPC_USE_FLOAT=0 must stop on the #error of
#                           the installed build_config.h, and the source tree's headers without
#                           AUVMPC_USE_FLOAT on their stand-in's
#   example.tune_weight     tune_weight.py: one NMPC weight over a few values on Table 2, the
#                           lags plotted side by side (needs matplotlib)
# What each example is and how to build it by hand: examples/README.md.

add_executable(example_firmware_loop firmware/firmware_loop.c firmware/board_host.c)
auvmpc_apply_c_settings(example_firmware_loop)
target_link_libraries(example_firmware_loop PRIVATE auvmpc auvmpc_data)
add_test(NAME example.firmware_loop COMMAND example_firmware_loop)
set_tests_properties(example.firmware_loop PROPERTIES LABELS "example;${AUVMPC_REAL}"
  PASS_REGULAR_EXPRESSION "end: mission complete" TIMEOUT 120)

if(AUVMPC_INSTALL AND AUVMPC_TOP_LEVEL)
  add_test(NAME example.find_package
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/find_package
            -DWORK_DIR=${PROJECT_BINARY_DIR}/examples/find_package
            -DPREFIX=${PROJECT_BINARY_DIR}/consumer/prefix -DGENERATOR=${CMAKE_GENERATOR}
            -DC_COMPILER=${CMAKE_C_COMPILER} -DCONFIG=$<CONFIG>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example_build.cmake)
  set_tests_properties(example.find_package PROPERTIES LABELS "example;consumer" TIMEOUT 120
    FIXTURES_REQUIRED auvmpc_installed)
endif()

# The plain-Makefile recipe, on the installed float library of cmake/auvmpc_install.cmake
# (AUVMPC_FLOAT_PREFIX, made by the fixture AUVMPC_FLOAT_FIXTURE).
if(AUVMPC_INSTALL AND AUVMPC_TOP_LEVEL AND AUVMPC_FLOAT_PREFIX)
  find_program(AUVMPC_GNU_MAKE NAMES gmake make DOC "GNU make, for example.makefile")
  if(AUVMPC_GNU_MAKE)
    foreach(mode build mismatch)
      if(mode STREQUAL "build")
        set(name example.makefile)
      else()
        set(name consumer.real_mismatch)
      endif()
      add_test(NAME ${name}
        COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                -DWORK_DIR=${PROJECT_BINARY_DIR}/examples/makefile-${mode}
                -DPREFIX=${AUVMPC_FLOAT_PREFIX} -DREAL=float -DMAKE=${AUVMPC_GNU_MAKE}
                -DC_COMPILER=${CMAKE_C_COMPILER}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/run_makefile_example.cmake)
      set_tests_properties(${name} PROPERTIES LABELS "example;consumer;float" TIMEOUT 120
        FIXTURES_REQUIRED ${AUVMPC_FLOAT_FIXTURE})
    endforeach()
  else()
    set(why "GNU make not found")
    foreach(name example.makefile consumer.real_mismatch)
      add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${why}")
      set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: "
        LABELS "example;consumer")
    endforeach()
    message(STATUS "auvmpc: example.makefile and consumer.real_mismatch skipped: ${why}")
  endif()
endif()

if(AUVMPC_BUILD_PYTHON)
  find_package(Python3 3.9 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME example.tune_weight
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tune_weight.py
              --values 10 80 --out ${PROJECT_BINARY_DIR}/examples/tune_weight_lags.png
      WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(example.tune_weight PROPERTIES LABELS "example;python" TIMEOUT 300
      ENVIRONMENT "AUVMPC_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}")
  endif()
endif()
