#!/usr/bin/env bash
# The wheel as a new user gets it (ctest package.wheel, and .ci/run): `pip wheel .` of this
# checkout, the wheel installed into a new empty virtual environment, then from a directory
# outside the tree, with no AUVMPC_* variable: `pyharness --version`, Table 2 flown in double
# and float through the console script and `python -m pyharness`, and the shipped files checked
# against the shipped schemas.
#   bash scripts/check_wheel.sh [PYTHON [WORK_DIR]]
# PYTHON (default python3) builds the wheel and makes the environment; WORK_DIR (default: a new
# temporary directory) is emptied first. Without a reachable package index (pip cannot fetch
# scikit-build-core) it prints "SKIPPED: ..." and exits 0 (ctest reports the test as skipped).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py=${1:-$(command -v python3 || command -v python)}
work=${2:-$(mktemp -d)}
rm -rf "$work"
mkdir -p "$work/wheel" "$work/elsewhere"
unset AUVMPC_BUILD_DIR AUVMPC_DATA_DIR PYTHONPATH
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1

if ! "$py" -m pip download --no-deps -q -d "$work/probe" scikit-build-core >/dev/null 2>&1; then
  echo "SKIPPED: pip cannot fetch scikit-build-core (no network or package index)"
  exit 0
fi

echo "== pip wheel $repo"
start=$(date +%s)
"$py" -m pip wheel --no-deps -q -w "$work/wheel" "$repo"
wheel=$(ls "$work"/wheel/pyharness-*.whl)
echo "   $(basename "$wheel") in $(($(date +%s) - start)) s"

echo "== new virtual environment $work/venv"
if ! "$py" -m venv "$work/venv" 2>/dev/null; then
  rm -rf "$work/venv"
  "$py" -m venv --without-pip "$work/venv"
fi
venv_py=$work/venv/bin/python
if "$venv_py" -m pip --version >/dev/null 2>&1; then
  "$venv_py" -m pip install -q "$wheel"
else
  "$py" -m pip --python "$venv_py" install -q "$wheel"
fi

cd "$work/elsewhere"
echo "== from $PWD"
"$work/venv/bin/pyharness" --version
"$work/venv/bin/pyharness" mission data/c_auv4_table2.json --real both --json both.json --quiet
"$venv_py" -m pyharness mission c_auv4_table2 --real float --guidance pp --quiet \
  --json pp_float.json
"$venv_py" - <<'PY'
import json, pathlib
import pyharness
from pyharness import paths

runs = json.loads(pathlib.Path("both.json").read_text())
assert [r["real"] for r in runs] == ["double", "float"], runs
pp = json.loads(pathlib.Path("pp_float.json").read_text())
for run in [*runs, pp]:
    assert run["completed"], run
    print(f"   {run['guidance']} {run['real']}: completed, max lag {run['lag']['max_abs']:.1f} s")
assert paths.installed() and paths.source_dir() is None, paths.PACKAGE_DIR
assert not (pathlib.Path.cwd() / "build").exists()
print(f"   libraries from {paths.native_dir()}")
from pyharness import schemas
for name in schemas.NAMES:  # shipped inside the package, with the data they describe
    schema = schemas.load(name)
    assert schema["$id"] == schemas.schema_id(name), name
assert paths.schema_dir() == paths.PACKAGED_SCHEMA_DIR, paths.schema_dir()
shipped = sorted(p.name for p in (paths.data_dir() / "campaigns").glob("*.json"))
assert paths.data_dir() == paths.PACKAGED_DATA_DIR and len(shipped) >= 6, shipped
print(f"   {len(schemas.NAMES)} schemas in {paths.schema_dir()}, {len(shipped)} campaigns in "
      f"{paths.data_dir() / 'campaigns'}")
try:
    import jsonschema  # noqa: F401  (not a dependency of the package)
except ImportError:
    print("   (jsonschema is not installed here: the schemas are checked against the data by "
          "the tests)")
PY
echo "package.wheel: OK"
