"""The JSON Schemas of docs/schemas (pyharness/schemas when installed): generated from the
harness's rules and committed as generated, valid draft 2020-12 with $id and descriptions, they
accept every shipped file and result, and they agree with the harness's own validation on every
valid and invalid mission and campaign document the other test suites hold (recorded by
conftest.py while those suites run), apart from the rules no schema can express
(pyharness.schemas.HARNESS_ONLY)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

jsonschema = pytest.importorskip("jsonschema")

from pyharness import Native, paths, schemas  # noqa: E402
from pyharness import campaign_file as cf  # noqa: E402
from pyharness.mission import MissionError, parse_mission  # noqa: E402

SUITES = ("test_mission_file.py", "test_world.py", "test_campaign.py", "test_cli.py",
          "test_campaign_generators.py")


def test_committed_schemas_are_the_generated_ones() -> None:
    for name, schema in schemas.build().items():
        path = paths.schema_dir() / schemas.file_name(name)
        assert path.read_text() == schemas.text(schema), (
            f"{path} is stale: python -m pyharness.schemas docs/schemas")


def _walk(node: Any, where: str, out: list[str]) -> None:
    if isinstance(node, dict):
        for key, value in node.get("properties", {}).items():
            if "description" not in value and "$ref" not in value:
                out.append(f"{where}.{key}")
        for key, value in node.items():
            _walk(value, f"{where}/{key}", out)
    elif isinstance(node, list):
        for i, value in enumerate(node):
            _walk(value, f"{where}[{i}]", out)


@pytest.mark.parametrize("name", schemas.NAMES)
def test_schema_is_draft_2020_12_with_id_and_descriptions(name: str) -> None:
    schema = schemas.load(name)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == schemas.DRAFT and schema["$id"] == schemas.schema_id(name)
    assert schema["title"] and schema["description"]
    undescribed: list[str] = []
    _walk(schema, name, undescribed)
    assert not undescribed, undescribed


def errors(name: str, document: Any) -> list[str]:
    return [f"{e.json_path}: {e.message}" for e in schemas.validator(name).iter_errors(document)]


def test_shipped_files_validate() -> None:
    data = paths.data_dir()
    assert errors("mission", json.loads((data / "c_auv4_table2.json").read_text())) == []
    assert errors("vehicle", json.loads((data / "c_auv4_surrogate.json").read_text())) == []
    files = sorted((data / "campaigns").glob("*.json"))
    assert len(files) >= 6
    for path in files:
        assert errors("campaign", json.loads(path.read_text())) == [], path
    for path in sorted((paths.REPO_ROOT / "tests" / "golden").glob("*.json")):
        assert errors("result", json.loads(path.read_text())) == [], path


def test_results_of_a_run_validate(tmp_path: Path, lib: Native) -> None:
    from pyharness.__main__ import main
    single, both = tmp_path / "one.json", tmp_path / "both.json"
    table2 = str(paths.data_dir() / "c_auv4_table2.json")
    assert main(["mission", table2, "--real", lib.real, "--quiet", "--json", str(single)]) == 0
    assert main(["mission", table2, "--real", lib.real, "--guidance", "both", "--quiet",
                 "--json", str(both)]) == 0
    for path in (single, both):
        assert errors("result", json.loads(path.read_text())) == [], path
    assert errors("result", {"mission": "x"})  # and a schema that refuses something


def _harness_refuses_later(record: dict[str, Any], document: Any) -> bool:
    """A document the checker accepts whose remaining errors the harness finds when the run is
    prepared (an inline model: its keys and ranges; a campaign's base: merged into missions)."""
    base_dir = Path(record["base_dir"]) if record["base_dir"] else None
    try:
        if record["kind"] == "mission":
            from pyharness.runner import prepare
            prepare(parse_mission(record["document"], "<recorded>", base_dir=base_dir), "los",
                    "default", "double")
        else:
            campaign = cf.parse_campaign(document, "<recorded>", base_dir or Path.cwd())
            for entry in campaign.missions:
                for draw in range(min(campaign.draws, 3)):
                    cf.check_mission(campaign, entry, draw)
    except (MissionError, cf.CampaignError):
        return True
    return False


@pytest.mark.skipif(os.environ.get("AUVMPC_TEST_REALS", "double").split(",")[0] != "double",
                    reason="the documents are the same for both real types: once is enough")
def test_schemas_agree_with_the_harness_on_every_example(tmp_path: Path) -> None:
    record = tmp_path / "documents.jsonl"
    here = Path(__file__).resolve().parent
    env = {**os.environ, "AUVMPC_SCHEMA_RECORD": str(record), "AUVMPC_TEST_REALS": "double",
           "PYTHONPATH": os.pathsep.join(filter(None, [str(paths.REPO_ROOT),
                                                       os.environ.get("PYTHONPATH")]))}
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           *(str(here / s) for s in SUITES)], env=env, cwd=paths.REPO_ROOT,
                          capture_output=True, text=True, timeout=1200)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    records = [json.loads(line) for line in record.read_text().splitlines()]
    counts = {(r["kind"], r["ok"]): 0 for r in records}
    for r in records:
        counts[(r["kind"], r["ok"])] += 1
    assert all(counts.get((kind, ok), 0) >= 5 for kind in ("mission", "campaign")
               for ok in (True, False)), counts
    disagreements, harness_only = [], 0
    seen: set[str] = set()
    for r in records:
        key = r["kind"] + r["document"]
        if key in seen:
            continue
        seen.add(key)
        document = json.loads(r["document"])
        found = errors(r["kind"], document)
        if r["ok"] and found:
            if not _harness_refuses_later(r, document):
                disagreements.append(f"schema refuses, harness accepts: {found[:2]} in "
                                     f"{r['document'][:300]}")
        elif not r["ok"] and not found:
            if any(part in (r["rule"] or "") for part in schemas.HARNESS_ONLY):
                harness_only += 1
            else:
                disagreements.append(f"harness refuses ({r['field']}: {r['rule']}), schema "
                                     f"accepts: {r['document'][:300]}")
    print(f"{len(seen)} distinct documents, {counts}, {harness_only} refused by harness-only "
          "rules")
    assert not disagreements, "\n".join(disagreements[:20])
