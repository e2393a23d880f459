# Every C test (tests/c/test_*.c) and every pytest file (tests/python/test_*.py) is registered
# once per real type, so a single `ctest` runs the whole matrix. New test files need no edit here.
# The shared fixture (tests/c/fixture.c: the shipped vehicle, Table 2, the helpers several test
# files use) is no test: it is built once per real type and linked into every test program.

file(GLOB AUVMPC_C_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/c/test_*.c)
foreach(real ${AUVMPC_REALS})
  set(core auvmpc_${real})
  set(sim auvmpc_sim_${real})
  if(TARGET ${sim})
    set(lib ${sim})
  else()
    set(lib ${core})
  endif()
  set(fixture auvmpc_test_fixture_${real})
  add_library(${fixture} STATIC ${CMAKE_CURRENT_SOURCE_DIR}/c/fixture.c)
  auvmpc_apply_c_settings(${fixture})
  target_include_directories(${fixture} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/c)
  target_link_libraries(${fixture} PUBLIC ${lib} auvmpc_data)
  foreach(src ${AUVMPC_C_TESTS})
    get_filename_component(name ${src} NAME_WE)
    set(exe ${name}_${real})
    add_executable(${exe} ${src})
    auvmpc_apply_c_settings(${exe})
    target_link_libraries(${exe} PRIVATE ${fixture})
    target_compile_definitions(${exe} PRIVATE
      AUVMPC_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
    add_test(NAME c.${name}.${real} COMMAND ${exe})
    set_tests_properties(c.${name}.${real} PROPERTIES LABELS "c;${real}")
  endforeach()
endforeach()

# The firmware library must not reference the heap: inspect the undefined symbols of every
# object in the archive.
foreach(real ${AUVMPC_REALS})
  add_test(NAME c.no_heap.${real}
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DARCHIVE=$<TARGET_FILE:auvmpc_${real}>
            -P ${PROJECT_SOURCE_DIR}/cmake/check_no_heap.cmake)
  set_tests_properties(c.no_heap.${real} PROPERTIES LABELS "c;${real}")
endforeach()

if(AUVMPC_BUILD_PYTHON)
  find_package(Python3 3.9 COMPONENTS Interpreter)
  if(NOT Python3_FOUND)
    message(WARNING "No Python 3 interpreter: the pytest suites are not registered")
  else()
    file(GLOB AUVMPC_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    foreach(real double float)
      foreach(src ${AUVMPC_PY_TESTS})
        get_filename_component(name ${src} NAME_WE)
        add_test(NAME py.${name}.${real}
          COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${src}
          WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
        set_tests_properties(py.${name}.${real} PROPERTIES
          LABELS "python;${real}"
          ENVIRONMENT "AUVMPC_BUILD_DIR=${PROJECT_BINARY_DIR};AUVMPC_TEST_REALS=${real};PYTHONPATH=${PROJECT_SOURCE_DIR}")
      endforeach()
    endforeach()

    # The house: every include and every call between modules runs down the floors of
    # tools/check_layers.py (core < model < solver, guidance, navigation < schedule < autopilot
    # < sim), and the calls stand on at most 8 floors.
    foreach(real ${AUVMPC_REALS})
      add_test(NAME layout.layers.${real}
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py
                --source ${PROJECT_SOURCE_DIR} --nm ${CMAKE_NM}
                --objects ${PROJECT_BINARY_DIR}/CMakeFiles/auvmpc_${real}.dir/csrc)
      set_tests_properties(layout.layers.${real} PROPERTIES LABELS "layout;${real}")
    endforeach()

    # The wheel as a new user gets it: pip wheel ., installed into a new virtual environment,
    # Table 2 flown in double and float from outside the tree (scripts/check_wheel.sh; skipped
    # with a message when pip cannot reach a package index).
    add_test(NAME package.wheel
      COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_wheel.sh ${Python3_EXECUTABLE}
              ${PROJECT_BINARY_DIR}/package-wheel)
    set_tests_properties(package.wheel PROPERTIES LABELS "package;python" TIMEOUT 900
      SKIP_REGULAR_EXPRESSION "SKIPPED: ")

    # Static types of the harness: mypy with the configuration of pyproject.toml [tool.mypy].
    execute_process(COMMAND ${Python3_EXECUTABLE} -m mypy --version
                    RESULT_VARIABLE mypy_rc OUTPUT_QUIET ERROR_QUIET)
    if(mypy_rc EQUAL 0)
      # The cache goes into the build tree: the test writes nothing into the checkout.
      add_test(NAME py.mypy COMMAND ${Python3_EXECUTABLE} -m mypy
               --cache-dir ${PROJECT_BINARY_DIR}/mypy_cache pyharness
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(py.mypy PROPERTIES LABELS "python;static" TIMEOUT 300)
    else()
      set(why "mypy not installed for ${Python3_EXECUTABLE} (python -m pip install -e '.[test]')")
      add_test(NAME py.mypy COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${why}")
      set_tests_properties(py.mypy PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: "
                           LABELS "python;static")
      message(STATUS "auvmpc: py.mypy skipped: ${why}")
    endif()
  endif()
endif()

# The top-level project configured with the bundled Arm toolchain file and default options must
# build the float firmware library with every host-only part off by itself (and without -fPIC).
# The test does exactly that in <build>/arm-toolchain (emptied first).
find_program(AUVMPC_ARM_GCC arm-none-eabi-gcc)
if(AUVMPC_ARM_GCC)
  # No tool prefix is passed: the toolchain file's default (arm-none-eabi- from PATH) is
  # what a user's plain configure gets.
  add_test(NAME build.arm_toolchain
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${PROJECT_BINARY_DIR}/arm-toolchain -DGENERATOR=${CMAKE_GENERATOR}
            -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
            -P ${PROJECT_SOURCE_DIR}/cmake/run_cross_build_test.cmake)
  set_tests_properties(build.arm_toolchain PROPERTIES LABELS "build;embedded" TIMEOUT 600)
else()
  set(why "arm-none-eabi-gcc not found (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi)")
  add_test(NAME build.arm_toolchain COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${why}")
  set_tests_properties(build.arm_toolchain PROPERTIES
    SKIP_REGULAR_EXPRESSION "SKIPPED: " LABELS "build;embedded")
  message(STATUS "auvmpc: build.arm_toolchain skipped: ${why}")
endif()

# One version number from one source: CMakeLists.txt's project(auvmpc VERSION ...), checked
# against CHANGELOG.md's newest heading, pyproject.toml's regex, the generated build_config.h
# and the Python package's --version (cmake/check_version.cmake).
set(version_python "")
if(Python3_Interpreter_FOUND)
  set(version_python -DPYTHON=${Python3_EXECUTABLE})
endif()
add_test(NAME build.version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DBUILD_CONFIG=${PROJECT_BINARY_DIR}/generated/config-${AUVMPC_REAL}/auvmpc/build_config.h
          ${version_python} -P ${PROJECT_SOURCE_DIR}/cmake/check_version.cmake)
set_tests_properties(build.version PROPERTIES LABELS "build" TIMEOUT 60)
