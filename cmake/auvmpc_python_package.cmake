# The Python package's native part, installed by a wheel build (scikit-build-core, which sets
# SKBUILD; pyproject.toml [tool.scikit-build]). The install prefix is then the wheel's
# platlib, so these rules put into the package itself, next to the Python sources that
# scikit-build-core copies from pyharness/:
#   pyharness/_native/   libauvmpc_py_<real>.so, auvmpc_cdef_<real>.h, auvmpc_constants_<real>.json
#                        of both real types (what pyharness.native loads)
#   pyharness/data/      the checkout's data/ (vehicles, the Table 2 mission, campaigns/),
#                        copied at build time: data/ stays the one source
#   pyharness/schemas/   docs/schemas/*.schema.json, the JSON Schemas of the file formats
# The firmware install rules (auvmpc_install.cmake) are off in a wheel build (AUVMPC_INSTALL).
if(NOT SKBUILD)
  return()
endif()
if(NOT AUVMPC_BUILD_PYTHON)
  message(FATAL_ERROR "a wheel build needs AUVMPC_BUILD_PYTHON=ON")
endif()
foreach(real double float)
  install(TARGETS auvmpc_py_${real}
    LIBRARY DESTINATION pyharness/_native RUNTIME DESTINATION pyharness/_native)
  install(FILES ${PROJECT_BINARY_DIR}/pyharness/auvmpc_cdef_${real}.h
                ${PROJECT_BINARY_DIR}/pyharness/auvmpc_constants_${real}.json
    DESTINATION pyharness/_native)
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION pyharness/data
  FILES_MATCHING PATTERN "*.json" PATTERN "*.md")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/schemas/ DESTINATION pyharness/schemas
  FILES_MATCHING PATTERN "*.schema.json")
