"""The README stays short and true: at most 300 lines, the two commands that scripts and CI
run, a mission block that validates and flies, a Python block that runs as written, a firmware
block that compiles against the build's headers, and links (README and docs/) that resolve.
docs/MISSION_FORMAT.md names every key of the mission schema."""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from pyharness import Native, paths
from pyharness.mission import parse_mission
from pyharness.runner import fly

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
DOCS = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "CHANGELOG.md"]
TEST_COMMAND = "bash scripts/test.sh"
MAIN_JOB = ("bash scripts/pyharness.sh mission data/c_auv4_table2.json --guidance both "
            "--preset both --out out/table2")


def _text() -> str:
    return README.read_text(encoding="utf-8")


def _blocks(language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```$", _text(), flags=re.S | re.M)


def test_readme_is_short() -> None:
    lines = _text().count("\n")
    assert lines <= 300, f"README.md has {lines} lines; the details belong in docs/"


def test_readme_has_the_two_commands() -> None:
    commands = [line.strip() for block in _blocks("sh") for line in block.splitlines()]
    assert TEST_COMMAND in commands
    assert MAIN_JOB in commands
    assert TEST_COMMAND in (ROOT / ".ci" / "run").read_text(encoding="utf-8")


def test_readme_mission_flies(lib: Native) -> None:
    (block,) = _blocks("json")
    assert 10 <= block.count("\n") <= 20
    mission = parse_mission(block, file="README.md")
    run = fly(mission, "los", "default", lib.real)
    assert run.completed
    assert all(a.actual is not None and abs(a.actual - a.scheduled) <= 1.0 for a in run.arrivals)


def test_readme_python_runs() -> None:
    (block,) = _blocks("python")
    assert block.count("\n") <= 12
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {"__name__": "readme"})  # noqa: S102
    assert out.getvalue().startswith("True ")


def _compiler() -> str | None:
    for name in (os.environ.get("CC", ""), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return name
    return None


@pytest.mark.parametrize("use_float", [0, 1])
def test_readme_firmware_loop_compiles(tmp_path: Path, use_float: int) -> None:
    build = paths.build_dir()
    generated = build / "generated" if build is not None else None
    compiler = _compiler()
    if generated is None or not (generated / "auvmpc" / "build_config.h").is_file():
        pytest.skip("no CMake build with generated headers")
    if compiler is None:
        pytest.skip("no C compiler")
    (block,) = _blocks("c")
    for call in ("auvmpc_model_init", "auvmpc_autopilot_settings_default",
                 "auvmpc_autopilot_init", "auvmpc_autopilot_start", "auvmpc_autopilot_step"):
        assert call + "(" in block
    source = tmp_path / "readme_loop.c"
    source.write_text(block, encoding="utf-8")
    result = subprocess.run(
        [compiler, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-fsyntax-only",
         f"-I{ROOT / 'include'}", f"-I{generated}", "-DAUVMPC_HAVE_BUILD_CONFIG=1",
         f"-DAUVMPC_USE_FLOAT={use_float}", str(source)],
        capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    text = re.sub(r"^```.*?^```$", "", path.read_text(encoding="utf-8"), flags=re.S | re.M)
    return {_slug(m) for m in re.findall(r"^#+ (.+)$", text, flags=re.M)}


@pytest.mark.parametrize("document", [README] + DOCS, ids=lambda p: p.name)
def test_links_resolve(document: Path) -> None:
    text = re.sub(r"^```.*?^```$", "", document.read_text(encoding="utf-8"), flags=re.S | re.M)
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target):
            continue
        file, _, anchor = target.partition("#")
        path = (document.parent / file).resolve() if file else document
        assert path.exists(), f"{document.name}: link to {target}: no such file"
        if anchor and path.suffix == ".md":
            assert anchor in _anchors(path), f"{document.name}: link to {target}: no such heading"


def _keys(node: Any, prefix: str, root: dict[str, Any], schemas: dict[str, Any]) -> set[str]:
    """Every dotted key of a schema node (arrays as NAME[].KEY), references followed."""
    if "$ref" in node:
        file, _, fragment = node["$ref"].partition("#")
        target: Any = schemas[file] if file else root
        root = target
        for part in fragment.strip("/").split("/") if fragment else []:
            target = target[part]
        node = target
    keys: set[str] = set()
    for group in ("anyOf", "oneOf", "allOf"):
        for option in node.get(group, []):
            keys |= _keys(option, prefix, root, schemas)
    if isinstance(node.get("items"), dict):
        keys |= _keys(node["items"], prefix[:-1] + "[].", root, schemas)
    for name, child in node.get("properties", {}).items():
        keys.add(prefix + name)
        keys |= _keys(child, prefix + name + ".", root, schemas)
    return keys


def test_mission_format_names_every_key() -> None:
    folder = ROOT / "docs" / "schemas"
    schemas = {p.name: json.loads(p.read_text(encoding="utf-8")) for p in folder.glob("*.json")}
    mission = schemas["mission.schema.json"]
    vehicle = _keys(schemas["vehicle.schema.json"], "", schemas["vehicle.schema.json"], schemas)
    text = (ROOT / "docs" / "MISSION_FORMAT.md").read_text(encoding="utf-8")
    named = set(re.findall(r"`([A-Za-z_][\w.\[\]]*)`", text))
    missing = []
    for key in sorted(_keys(mission, "", mission, schemas)):
        if key.startswith(("model.", "plant.model.")):
            continue  # a vehicle object: its keys are the vehicle table's
        short = key[len("controller."):] if key.startswith("controller.") else key
        if key not in named and short not in named:  # the generated table drops "controller."
            missing.append(key)
    missing += [f"vehicle {key}" for key in sorted(vehicle) if key not in named]
    assert not missing, f"docs/MISSION_FORMAT.md does not name: {', '.join(missing)}"
