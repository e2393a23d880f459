# One function builds every variant of the library (real type x static/shared), so that the
# float and double builds differ only in AUVMPC_USE_FLOAT.

set(AUVMPC_WARNING_FLAGS
  -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wfloat-equal -Wshadow -Wvla)
if(AUVMPC_WERROR)
  list(APPEND AUVMPC_WARNING_FLAGS -Werror)
endif()

# Applies the project's language level and warnings to any target of ours (library or test).
function(auvmpc_apply_c_settings target)
  set_target_properties(${target} PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE ${AUVMPC_WARNING_FLAGS})
  endif()
endfunction()

# The usage requirements of the library headers for one real type, with @p scope (PUBLIC for a
# library, PRIVATE for a program compiled against the headers only): the include directories
# (that real type's generated auvmpc/build_config.h first, so that it and not the source tree's
# stand-in is the one config.h includes; then the sources and the generated data headers),
# AUVMPC_USE_FLOAT (the value build_config.h records; said again for code that reads it before
# any auvmpc header), and AUVMPC_HAVE_BUILD_CONFIG=1, with which the stand-in is an #error, so
# an include path that lost the generated header cannot go unnoticed.
function(auvmpc_use_headers target scope real)
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/config-${real}>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated> $<INSTALL_INTERFACE:include>)
  if(real STREQUAL "float")
    target_compile_definitions(${target} ${scope} AUVMPC_USE_FLOAT=1)
  else()
    target_compile_definitions(${target} ${scope} AUVMPC_USE_FLOAT=0)
  endif()
  target_compile_definitions(${target} ${scope} AUVMPC_HAVE_BUILD_CONFIG=1)
endfunction()

function(auvmpc_add_library target real kind sources)
  add_library(${target} ${kind} ${sources})
  auvmpc_use_headers(${target} PUBLIC ${real})
  # Position-independent code only where it is needed: the shared libraries of the Python
  # harness. The firmware and simulator archives are linked at fixed addresses (or into a PIE
  # executable by a compiler that defaults to -fPIE), so they get the compiler's default.
  if(kind MATCHES "^(SHARED|MODULE)$")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  auvmpc_apply_c_settings(${target})
  # The library never reads errno, so libm may skip setting it: sqrt becomes one instruction
  # (VSQRT on a Cortex-M4F) instead of a call with an error path. Results are unchanged.
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -fno-math-errno)
  endif()
  # One section per function and object, so that a firmware linked with --gc-sections keeps
  # only what it calls (the inspection functions, the test plant, the unused validators),
  # whatever CMAKE_C_FLAGS the firmware's own build sets: on the M4 image the library as
  # linked is 24.1 KB at -O2 without them and 19.7 KB with them.
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang" AND STATIC STREQUAL kind)
    target_compile_options(${target} PRIVATE -ffunction-sections -fdata-sections)
  endif()
  if(NOT WIN32)
    target_link_libraries(${target} PUBLIC m)
  endif()
endfunction()

# The harness's shared library plus the cffi declarations, produced by the C preprocessor from
# the public headers (the firmware face auvmpc.h, then the host-side sim.h: nothing retyped by
# hand), and the values of the public macros as
# JSON (auvmpc_constants_<real>, tools/constants_json.c), all in <build>/pyharness/. The
# declarations and the constants see the same sizes as the library (auvmpc/build_config.h).
function(auvmpc_add_python_library real sources)
  set(target auvmpc_py_${real})
  auvmpc_add_library(${target} ${real} SHARED "${sources}")
  set(outdir ${PROJECT_BINARY_DIR}/pyharness)
  set_target_properties(${target} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${outdir} RUNTIME_OUTPUT_DIRECTORY ${outdir})
  if(real STREQUAL "float")
    set(flag 1)
  else()
    set(flag 0)
  endif()
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/auvmpc/*.h)
  set(build_config ${PROJECT_BINARY_DIR}/generated/config-${real}/auvmpc/build_config.h)
  set(cdef ${outdir}/auvmpc_cdef_${real}.h)
  add_custom_command(OUTPUT ${cdef}
    COMMAND ${CMAKE_C_COMPILER} -E -P -std=c99 -DAUVMPC_USE_FLOAT=${flag}
            -DAUVMPC_HAVE_BUILD_CONFIG=1 -I${PROJECT_BINARY_DIR}/generated/config-${real}
            -I${PROJECT_SOURCE_DIR}/include
            -I${PROJECT_BINARY_DIR}/generated -include auvmpc/auvmpc.h
            ${PROJECT_SOURCE_DIR}/include/auvmpc/sim.h -o ${cdef}
    DEPENDS ${headers} ${build_config}
    COMMENT "cffi declarations for ${real}")

  # A host program compiled against the headers exactly as the library is (it links nothing:
  # every value it prints is a macro), run at build time to write the JSON.
  set(constants auvmpc_constants_${real})
  add_executable(${constants} ${PROJECT_SOURCE_DIR}/tools/constants_json.c)
  auvmpc_apply_c_settings(${constants})
  auvmpc_use_headers(${constants} PRIVATE ${real})
  set(json ${outdir}/auvmpc_constants_${real}.json)
  add_custom_command(OUTPUT ${json}
    COMMAND ${constants} ${json}
    DEPENDS ${constants}
    COMMENT "public constants of auvmpc (${real}) as JSON")

  add_custom_target(${target}_cdef ALL DEPENDS ${cdef} ${json})
  add_dependencies(${target} ${target}_cdef)
endfunction()

# Writes a header with a designated initializer of auvmpc_model_params from a parameter JSON
# file. Bounds in the file are in degrees for the rudders; the struct takes radians.
function(auvmpc_generate_params_header json out macro)
  file(READ ${json} text)
  set(fields rho m Iz xg X_udot Y_vdot Y_rdot N_vdot N_rdot X_u Y_v Y_r N_v N_r D_quad C_L
             l_delta K_T D_p)
  set(body "")
  foreach(f ${fields})
    string(JSON value GET "${text}" ${f})
    string(APPEND body "    .${f} = AUVMPC_R(${value}), \\\n")
  endforeach()
  # The cross-flow drag and lift coefficients are optional in a parameter file (absent: 0,
  # the field's value when the designated initializer leaves it out).
  foreach(f Y_vv Y_rr N_vv N_rr Y_uv Y_ur N_uv N_ur)
    string(JSON value ERROR_VARIABLE missing GET "${text}" ${f})
    if(NOT missing)
      string(APPEND body "    .${f} = AUVMPC_R(${value}), \\\n")
    endif()
  endforeach()
  string(JSON ftlo GET "${text}" bounds F_T 0)
  string(JSON fthi GET "${text}" bounds F_T 1)
  string(JSON d2lo GET "${text}" bounds delta2_deg 0)
  string(JSON d2hi GET "${text}" bounds delta2_deg 1)
  string(JSON d4lo GET "${text}" bounds delta4_deg 0)
  string(JSON d4hi GET "${text}" bounds delta4_deg 1)
  string(APPEND body "    .F_T_min = AUVMPC_R(${ftlo}), .F_T_max = AUVMPC_R(${fthi}), \\\n")
  string(APPEND body "    .delta2_min = AUVMPC_DEG2RAD(AUVMPC_R(${d2lo})), \\\n")
  string(APPEND body "    .delta2_max = AUVMPC_DEG2RAD(AUVMPC_R(${d2hi})), \\\n")
  string(APPEND body "    .delta4_min = AUVMPC_DEG2RAD(AUVMPC_R(${d4lo})), \\\n")
  string(APPEND body "    .delta4_max = AUVMPC_DEG2RAD(AUVMPC_R(${d4hi})) \\\n")
  get_filename_component(name ${json} NAME)
  set(content "/* Generated by CMake from data/${name}; do not edit. */
#ifndef ${macro}_H
#define ${macro}_H
#include \"auvmpc/model.h\"
/** Initializer of auvmpc_model_params: auvmpc_model_params p = ${macro}_PARAMS; */
#define ${macro}_PARAMS { \\
${body}}
#endif
")
  file(GENERATE OUTPUT ${out} CONTENT "${content}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${json})
endfunction()

# Writes a header with a mission's waypoints, current and initial state as C initializers
# (for C tests and benchmarks that run missions without Python).
function(auvmpc_generate_mission_header json out macro)
  file(READ ${json} text)
  string(JSON count LENGTH "${text}" waypoints)
  math(EXPR last "${count} - 1")
  set(body "")
  foreach(i RANGE ${last})
    string(JSON x GET "${text}" waypoints ${i} x)
    string(JSON y GET "${text}" waypoints ${i} y)
    string(JSON t GET "${text}" waypoints ${i} t)
    string(APPEND body "    {AUVMPC_R(${x}), AUVMPC_R(${y}), AUVMPC_R(${t})}, \\\n")
  endforeach()
  string(JSON speed GET "${text}" current speed)
  string(JSON direction GET "${text}" current direction_deg)
  string(JSON radius GET "${text}" acceptance_radius)
  set(state "")
  foreach(f x y psi_deg u v r)
    string(JSON v GET "${text}" initial_state ${f})
    if(f STREQUAL "psi_deg")
      string(APPEND state "AUVMPC_DEG2RAD(AUVMPC_R(${v})), ")
    else()
      string(APPEND state "AUVMPC_R(${v}), ")
    endif()
  endforeach()
  get_filename_component(name ${json} NAME)
  file(GENERATE OUTPUT ${out} CONTENT "/* Generated by CMake from data/${name}; do not edit. */
#ifndef ${macro}_H
#define ${macro}_H
#include \"auvmpc/config.h\"
#define ${macro}_WAYPOINT_COUNT ${count}
/** Initializer of auvmpc_guidance_waypoint[${macro}_WAYPOINT_COUNT]. */
#define ${macro}_WAYPOINTS { \\
${body}}
#define ${macro}_CURRENT_SPEED AUVMPC_R(${speed})
#define ${macro}_CURRENT_DIRECTION AUVMPC_DEG2RAD(AUVMPC_R(${direction}))
#define ${macro}_ACCEPTANCE_RADIUS AUVMPC_R(${radius})
#define ${macro}_INITIAL_STATE { ${state}}
#endif
")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${json})
endfunction()
