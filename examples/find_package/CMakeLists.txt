# A firmware project of your own that uses an installed auvmpc (docs/EMBEDDED.md, "With find_package"):
#
#   cmake -S . -B build-fw -DCMAKE_BUILD_TYPE=Release -DAUVMPC_REAL=float \
#         -DAUVMPC_BUILD_TESTS=OFF -DAUVMPC_BUILD_PYTHON=OFF -DAUVMPC_BUILD_BENCH=OFF
#   cmake --build build-fw && cmake --install build-fw --prefix /opt/auvmpc
#   cmake -S examples/find_package -B build-example -DCMAKE_PREFIX_PATH=/opt/auvmpc
#   cmake --build build-example && build-example/auvmpc_example
#
# ctest example.find_package builds and runs it against the install of consumer.install.
cmake_minimum_required(VERSION 3.19)
project(auvmpc_example LANGUAGES C)

find_package(auvmpc 0.4 CONFIG REQUIRED)
message(STATUS "auvmpc ${auvmpc_VERSION}, real type ${auvmpc_REAL}, from ${auvmpc_DIR}")

add_executable(auvmpc_example main.c)
set_target_properties(auvmpc_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(auvmpc_example PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Werror)
endif()
# The real type and the sizes come with the target: nothing to define here.
target_link_libraries(auvmpc_example PRIVATE auvmpc::auvmpc auvmpc::data)
