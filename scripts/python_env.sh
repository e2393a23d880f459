# Sourced by scripts/test.sh and scripts/pyharness.sh (not run on its own): picks the Python
# the harness runs with, and sets it up when it lacks what the command needs, so that each of
# the README's commands works alone on a fresh clone.
#
#   auvmpc_python EXTRAS MODULE...   sets $python to an interpreter that imports every MODULE:
#     1. $AUVMPC_PYTHON if set (used as it is: nothing is installed into it);
#     2. else the first python3 (else python) on PATH, if it already imports every MODULE (an
#        active virtual environment, or a machine set up by hand);
#     3. else the project's virtual environment $AUVMPC_VENV (default <repo>/.venv), created if
#        missing, with `pip install -e '.[EXTRAS]'` run in it when a MODULE is missing there.
# No root and no system pip install: this works where the system Python refuses pip (PEP 668,
# Debian's python3). If `python3 -m venv` cannot bootstrap pip (Debian without python3-venv),
# the environment is made --without-pip and filled by the system's pip (`pip --python`).
# Needs the network (or a pip index) the first time only.

auvmpc_repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

auvmpc_imports() { # PYTHON MODULE...: true if PYTHON imports every MODULE
  local py=$1
  shift
  "$py" - "$@" >/dev/null 2>&1 <<'PY'
import importlib.util, sys
sys.exit(0 if all(importlib.util.find_spec(m) for m in sys.argv[1:]) else 1)
PY
}

auvmpc_python() { # EXTRAS MODULE...
  local extras=$1
  shift
  if [ -n "${AUVMPC_PYTHON:-}" ]; then
    python=$AUVMPC_PYTHON
    return 0
  fi
  local system
  system=$(command -v python3 || command -v python || true)
  if [ -z "$system" ]; then
    echo "error: no python3 or python on PATH (Python >= 3.9 is needed)" >&2
    return 1
  fi
  if auvmpc_imports "$system" "$@"; then
    python=$system
    return 0
  fi
  local venv=${AUVMPC_VENV:-$auvmpc_repo/.venv}
  python=$venv/bin/python
  if [ ! -x "$python" ]; then
    echo "== $system lacks some of: $*; creating the virtual environment $venv" >&2
    if ! "$system" -m venv "$venv" >&2; then
      rm -rf "$venv"
      echo "== $system -m venv could not install pip; retrying without it" >&2
      "$system" -m venv --without-pip "$venv" >&2
    fi
  fi
  if ! auvmpc_imports "$python" "$@"; then
    echo "== pip install -e '.[$extras]' into $venv" >&2
    local pip=("$python" -m pip)
    if ! "$python" -m pip --version >/dev/null 2>&1; then
      if "$system" -m pip --version >/dev/null 2>&1; then
        pip=("$system" -m pip --python "$python")
      else
        echo "error: $venv has no pip and neither has $system: install python3-venv or" \
             "python3-pip (Debian), or set AUVMPC_PYTHON to a Python that has $*" >&2
        return 1
      fi
    fi
    (cd "$auvmpc_repo" && "${pip[@]}" install -e ".[$extras]") >&2
    if ! auvmpc_imports "$python" "$@"; then
      echo "error: $python still lacks some of: $*" >&2
      return 1
    fi
  fi
}
