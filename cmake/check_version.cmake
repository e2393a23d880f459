# ctest build.version: one version number, from one source (project(auvmpc VERSION ...) in
# CMakeLists.txt), everywhere it is shown.
#
#   cmake -DSOURCE_DIR=<repo> -DVERSION=<PROJECT_VERSION> -DBUILD_CONFIG=<generated header>
#         [-DPYTHON=<python>] -P check_version.cmake
#
# Checks: CHANGELOG.md's `##` headings all name a version, newest first, the first being
# VERSION (entries go under it as `###`, never in a section of no version); pyproject.toml
# takes its version from CMakeLists.txt with a regex that finds VERSION there; the generated
# build_config.h records it (AUVMPC_BUILD_VERSION); pyharness/_version.py gives it, and so does
# `python -m pyharness --version` when the package imported is this tree's (an installed copy,
# e.g. an editable install of another checkout, would shadow it: then that check is skipped
# with a message).
cmake_minimum_required(VERSION 3.19)

set(failures "")

# ---- CHANGELOG.md -----------------------------------------------------------------------------
file(STRINGS ${SOURCE_DIR}/CHANGELOG.md headings REGEX "^## ")
set(previous "")
set(first "")
foreach(heading IN LISTS headings)
  if(NOT heading MATCHES "^## ([0-9]+\\.[0-9]+\\.[0-9]+)( |$)")
    list(APPEND failures "CHANGELOG.md: '${heading}' names no version: file it under the "
         "newest version's heading as '### ...'")
    continue()
  endif()
  set(v ${CMAKE_MATCH_1})
  if(NOT first)
    set(first ${v})
  endif()
  if(previous AND NOT v VERSION_LESS previous)
    list(APPEND failures "CHANGELOG.md: ${v} comes after ${previous} (newest first)")
  endif()
  set(previous ${v})
endforeach()
if(NOT first STREQUAL VERSION)
  list(APPEND failures "CHANGELOG.md: the newest version is '${first}', CMakeLists.txt says ${VERSION}")
endif()

# ---- pyproject.toml: the version is dynamic, read from CMakeLists.txt -------------------------
file(READ ${SOURCE_DIR}/pyproject.toml pyproject)
if(NOT pyproject MATCHES "dynamic = \\[\"version\"\\]"
   OR NOT pyproject MATCHES "provider = \"scikit_build_core.metadata.regex\"\ninput = \"CMakeLists.txt\"")
  list(APPEND failures "pyproject.toml: the version is not read from CMakeLists.txt")
endif()
file(READ ${SOURCE_DIR}/CMakeLists.txt cmakelists)
if(NOT cmakelists MATCHES "project\\(auvmpc VERSION ([0-9.]+)" OR NOT CMAKE_MATCH_1 STREQUAL VERSION)
  list(APPEND failures "CMakeLists.txt: pyproject's regex finds '${CMAKE_MATCH_1}', not ${VERSION}")
endif()

# ---- the generated build_config.h -------------------------------------------------------------
file(STRINGS ${BUILD_CONFIG} recorded REGEX "^#define AUVMPC_BUILD_VERSION ")
if(NOT recorded STREQUAL "#define AUVMPC_BUILD_VERSION \"${VERSION}\"")
  list(APPEND failures "${BUILD_CONFIG}: '${recorded}', expected ${VERSION}")
endif()

# ---- Python: the package's version and --version ----------------------------------------------
if(PYTHON)
  execute_process(
    COMMAND ${PYTHON} -S -c "import runpy, sys; print(runpy.run_path(sys.argv[1])['__version__'])"
            ${SOURCE_DIR}/pyharness/_version.py
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0 OR NOT out STREQUAL VERSION)
    list(APPEND failures "pyharness/_version.py gives '${out}' (${rc}) ${err}, expected ${VERSION}")
  endif()
  set(ENV{PYTHONPATH} ${SOURCE_DIR})
  execute_process(COMMAND ${PYTHON} -c "import pyharness; print(pyharness.__file__)"
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE where ERROR_VARIABLE err
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(REAL_PATH ${SOURCE_DIR}/pyharness/__init__.py own)
  if(rc EQUAL 0 AND EXISTS "${where}")
    file(REAL_PATH ${where} where)
  endif()
  if(rc EQUAL 0 AND where STREQUAL own)
    execute_process(COMMAND ${PYTHON} -m pyharness --version WORKING_DIRECTORY ${SOURCE_DIR}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT rc EQUAL 0 OR NOT out MATCHES " ${VERSION} ")
      list(APPEND failures "python -m pyharness --version says '${out}${err}', expected ${VERSION}")
    else()
      message(STATUS "python -m pyharness --version: ${out}")
    endif()
  elseif(rc EQUAL 0)
    message(STATUS "python -m pyharness --version not checked: this Python imports pyharness "
                   "from ${where}, not from ${SOURCE_DIR} (an installed copy shadows the tree)")
  else()
    message(STATUS "python -m pyharness --version not checked: pyharness does not import (${err})")
  endif()
endif()

if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "version ${VERSION} is not the one shown everywhere:\n  ${text}")
endif()
message(STATUS "version ${VERSION}: CMakeLists.txt, CHANGELOG.md, pyproject.toml, build_config.h, pyharness")
