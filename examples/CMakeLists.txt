# The examples (README "Examples"), built with the tests and run by ctest:
#   example.firmware_loop   firmware/: a bare-metal control loop (static autopilot, started
#                           before the loop, stepped at 10 Hz from the navigation callback,
#                           every status handled) on a simulated board, flying Table 2
#   example.find_package    find_package/: a project of your own using the installed package
#                           (the install of consumer.install)
#   example.tune_weight     tune_weight.py: one NMPC weight over a few values on Table 2, the
#                           lags plotted side by side (needs matplotlib)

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
