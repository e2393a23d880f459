#!/usr/bin/env bash
# The project's one test command (README "Quick start"; CI runs it through .ci/run), complete on
# its own on a fresh clone: picks or sets up the Python of the pytest suites
# (scripts/python_env.sh: the python3 on PATH if it has every test dependency, else the
# project's virtual environment .venv, created and filled with `pip install -e '.[test,plots]'`
# when needed, no root), configures build/ in Release, builds it, and runs every registered
# test (C tests per real type, the no-heap check, the pytest suites, the schemas, the examples,
# the consumer builds, the wheel in a fresh virtual environment, ...).
#   bash scripts/test.sh                 # everything
#   bash scripts/test.sh -R consumer     # extra arguments go to ctest
#   AUVMPC_PYTHON=/usr/bin/python3.12 bash scripts/test.sh   # that Python, as it is
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck source=scripts/python_env.sh
source scripts/python_env.sh

# The modules of the test and plots extras of pyproject.toml (import names).
auvmpc_python "test,plots" cffi numpy pytest hypothesis casadi mypy dask distributed \
  jsonschema matplotlib tqdm
echo "== Python of the tests: $python" >&2

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "-DPython3_EXECUTABLE=$python"
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2 "$@"
