# Benchmarks: programs that print numbers, never timed tests.
#   auvmpc_bench [updates] [N] [kmax] [preset]  closed-loop C/GMRES updates, real type
#                                        AUVMPC_REAL; preset "default" (the default) or "paper"
#                                        (links auvmpc, i.e. auvmpc_<AUVMPC_REAL>)
#   auvmpc_bench_float / _double         the same for each real type built (auvmpc_<real>)
#   auvmpc_bench_n100                    built with AUVMPC_N_MAX=100 for the cost-versus-N sweep
# Deterministic counts: valgrind --tool=callgrind ./auvmpc_bench 2000 (divide by the updates).

# auvmpc_bench_navigation_<real>: the navigation filter's calls (bench/callgrind_navigation.sh)
foreach(real ${AUVMPC_REALS})
  add_executable(auvmpc_bench_navigation_${real} bench_navigation.c)
  auvmpc_apply_c_settings(auvmpc_bench_navigation_${real})
  target_link_libraries(auvmpc_bench_navigation_${real} PRIVATE auvmpc_${real} auvmpc_data)
endforeach()

foreach(real ${AUVMPC_REALS})
  add_executable(auvmpc_bench_${real} bench_cgmres.c)
  auvmpc_apply_c_settings(auvmpc_bench_${real})
  target_link_libraries(auvmpc_bench_${real} PRIVATE auvmpc_${real} auvmpc_data)
endforeach()

add_executable(auvmpc_bench bench_cgmres.c)
auvmpc_apply_c_settings(auvmpc_bench)
target_link_libraries(auvmpc_bench PRIVATE auvmpc auvmpc_data)

# A private build of the library with room for N = 100 (the default AUVMPC_N_MAX is smaller to
# keep a float workspace within a microcontroller's RAM budget). It compiles the sources itself
# with its own -DAUVMPC_N_MAX and does not link the auvmpc targets, so it carries no
# AUVMPC_HAVE_BUILD_CONFIG: config.h takes the -D values and defaults, not build_config.h.
add_executable(auvmpc_bench_n100 bench_cgmres.c ${AUVMPC_CORE_SOURCES})
auvmpc_apply_c_settings(auvmpc_bench_n100)
target_include_directories(auvmpc_bench_n100 PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(auvmpc_bench_n100 PRIVATE AUVMPC_N_MAX=100
                           AUVMPC_USE_FLOAT=$<IF:$<STREQUAL:${AUVMPC_REAL},float>,1,0>)
target_link_libraries(auvmpc_bench_n100 PRIVATE auvmpc_data m)
