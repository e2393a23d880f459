#!/usr/bin/env bash
# `python -m pyharness ARGS...` from this checkout, complete on its own on a fresh clone (the
# README's main job: bash scripts/pyharness.sh mission data/c_auv4_table2.json --guidance both
# --preset both --out out/table2). Picks or sets up the Python as scripts/test.sh does
# (scripts/python_env.sh: the python3 on PATH if it has cffi, numpy, matplotlib and tqdm, else
# the project's .venv with `pip install -e '.[plots]'`), then runs the harness of this checkout
# (its C libraries are built into build/ by CMake on first use). Exit status: the harness's.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/python_env.sh
source "$repo/scripts/python_env.sh"
auvmpc_python "plots" cffi numpy matplotlib tqdm
export PYTHONPATH="$repo${PYTHONPATH:+:$PYTHONPATH}"
exec "$python" -m pyharness "$@"
