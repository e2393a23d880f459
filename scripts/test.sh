#!/usr/bin/env bash
# The project's one test command (README "Quick start"; CI runs it through .ci/run):
# configure build/ in Release, build it, and run every registered test (C tests per real type,
# the no-heap check, the pytest suites, the consumer builds).
#   bash scripts/test.sh                 # everything
#   bash scripts/test.sh -R consumer     # extra arguments go to ctest
# The pytest suites run with the first python3 (else python) on PATH: the one pip installed the
# harness into when an environment is active.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

python_args=()
python=$(command -v python3 || command -v python || true)
if [ -n "$python" ]; then
  python_args=("-DPython3_EXECUTABLE=$python")
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${python_args[@]}"
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2 "$@"
