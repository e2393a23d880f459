"""``pyharness vehicle-header``: a vehicle file as a C initializer that compiles in both real
types and holds the numbers the harness's library holds; a file the library refuses writes no
header."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from pyharness import paths
from pyharness.native import load
from pyharness.cli_vehicle_header import default_macro
from pyharness.params import read_document, struct_fields
from test_cli import harness

PROGRAM = """#include <stdio.h>
#include "auvmpc/model.h"
#include "vehicle.h"
int main(void)
{
    const auvmpc_model_params p = %s_PARAMS;
    auvmpc_model model;
    const auvmpc_real *v = (const auvmpc_real *)&p;
    size_t i;
    if (auvmpc_model_init(&model, &p) != AUVMPC_STATUS_OK) {
        return 3;
    }
    for (i = 0; i < sizeof p / sizeof *v; ++i) {
        printf("%%.17g\\n", (double)v[i]);
    }
    return 0;
}
"""


@pytest.mark.parametrize("real", ["double", "float"])
def test_the_header_compiles_and_holds_the_vehicle(tmp_path: Path, real: str) -> None:
    gcc = shutil.which("gcc")
    build = paths.build_dir()
    library = build / f"libauvmpc_{real}.a" if build is not None else Path("-")
    if gcc is None or not library.is_file():
        pytest.skip(f"needs gcc and {library}")
    done = harness("vehicle-header", "c_auv4_surrogate", "--macro", "MY_AUV", "--out",
                   str(tmp_path / "vehicle.h"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    (tmp_path / "main.c").write_text(PROGRAM % "MY_AUV")
    config = library.parent / "generated" / f"config-{real}"
    subprocess.run([gcc, "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion",
                    "-Wdouble-promotion", "-Werror", "-I", str(config),  # before the source tree's
                    "-I", str(paths.REPO_ROOT / "include"), "-I", str(tmp_path), str(tmp_path / "main.c"),
                    str(library), "-lm", "-o", str(tmp_path / "main")], check=True)
    values = [float(line) for line in subprocess.run(
        [str(tmp_path / "main")], check=True, capture_output=True, text=True).stdout.split()]
    native = load(real)
    expected = struct_fields(native)
    stored = native.ffi.new("auvmpc_model_params *", expected)
    assert values == [float(getattr(stored, name)) for name in expected]


def test_a_refused_vehicle_writes_no_header(tmp_path: Path) -> None:
    document = read_document()
    document["Iz"] = -1.0
    bad = tmp_path / "bad_vehicle.json"
    bad.write_text(json.dumps(document))
    done = harness("vehicle-header", str(bad), "--out", str(tmp_path / "v.h"), cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.strip().startswith(f"error: {bad}: Iz: ")
    assert not (tmp_path / "v.h").exists()
    done = harness("vehicle-header", "c_auv4_surrogate", "--macro", "1X", cwd=tmp_path)
    assert done.returncode == 2 and "--macro: must be a C identifier" in done.stderr


def test_default_macro_is_a_c_identifier() -> None:
    assert default_macro("data/remus-100.v2.json") == "AUVMPC_REMUS_100_V2"
