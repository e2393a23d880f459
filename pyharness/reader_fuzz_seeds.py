"""The valid examples the readers' fuzz (:mod:`pyharness.reader_fuzz`) mutates: every shipped
file, every JSON example of the README and docs/, and the shipped files combined as the tests
combine them, by reader."""

from __future__ import annotations

import copy
import functools
import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Optional

from pyharness import constants, fields, paths, settings
from pyharness.native import load

READERS = ("mission", "campaign", "vehicle")


def _json_blocks(markdown: Path) -> Iterator[Any]:
    for block in re.findall(r"```json\n(.*?)```", markdown.read_text(encoding="utf-8"), re.S):
        try:
            yield json.loads(block)
        except ValueError:
            continue  # an excerpt ("{...}"), not a document


def _kind(document: Any) -> Optional[str]:
    if not isinstance(document, dict):
        return None
    if "waypoints" in document:
        return "mission"
    if "missions" in document:
        return "campaign"
    return "vehicle" if "bounds" in document and "rho" in document else None


def _controller_of_the_preset() -> dict[str, Any]:
    """Every controller key at the default preset's value (read from the library), so that
    every key of the table is in a valid example."""
    native = load("double")
    flown = settings.build(native, {}, "los", "default", 25.0)
    out: dict[str, Any] = {"preset": "default", "guidance": "los"}
    distances = {int(getattr(native.lib, c)): name
                 for name, c in constants.SCHEDULE_DISTANCE_CONSTANTS.items()}
    for row in fields.CONTROLLER:
        if not row.member:
            continue
        owner, name = settings.member_owner(flown, row.member)
        raw = getattr(owner, name)
        value: Any
        if row.kind == "vector":
            value = [float(v) / row.factor for v in raw]
        elif row.kind == "boolean":
            value = bool(raw)
        elif row.kind == "integer":
            value = int(raw)
        elif row.kind == "choice":
            value = distances[int(raw)]
        else:
            value = float(raw) / row.factor
        parent, _, key = row.key.rpartition(".")
        (out.setdefault(parent, {}) if parent else out)[key] = value
    return out


@functools.lru_cache(maxsize=None)
def seeds() -> dict[str, tuple[tuple[str, Any], ...]]:
    """Every valid example per reader, by name: the shipped files, the JSON examples of the
    documentation, and the shipped files combined (Table 2 in each campaign's world, with an
    inline vehicle, with every controller key, a campaign of every distribution)."""
    found: dict[str, list[tuple[str, Any]]] = {reader: [] for reader in READERS}
    data = paths.data_dir()
    for path in [*sorted(data.glob("*.json")), *sorted((data / "campaigns").glob("*.json"))]:
        document = json.loads(path.read_text(encoding="utf-8"))
        kind = _kind(document)
        if kind is not None:
            found[kind].append((path.name, document))
    root = paths.REPO_ROOT
    for markdown in [root / "README.md", *sorted((root / "docs").glob("*.md"))]:
        if markdown.is_file():
            for i, document in enumerate(_json_blocks(markdown)):
                kind = _kind(document)
                if kind is not None:
                    found[kind].append((f"{markdown.name}#{i}", document))
    table2 = json.loads((data / "c_auv4_table2.json").read_text(encoding="utf-8"))
    vehicle = json.loads((data / "c_auv4_surrogate.json").read_text(encoding="utf-8"))
    for path in sorted((data / "campaigns").glob("*.json")):
        base = json.loads(path.read_text(encoding="utf-8"))["base"]
        found["mission"].append((f"table2+{path.stem}", {**copy.deepcopy(table2), **base}))
    found["mission"] += [
        ("table2+inline", {**table2, "model": vehicle,
                           "plant": {"model": vehicle, "scale": {"D_quad": 1.2},
                                     "thrust_gain": 0.9}}),
        ("table2+controller", {**table2, "controller": _controller_of_the_preset()}),
        ("table2+world", {**table2, "plant": {"model": "c_auv4_surrogate",
                                              "scale": {"C_L": 0.85}},
                          "actuators": {"rudder_rate_deg_s": None, "rudder_tau_s": 0.2},
                          "sensors": {"seed": 2 ** 64 - 1,
                                      "state_noise": {"position_m": 0.5}},
                          "navigation": {"filter": "none"}})]
    found["campaign"].append(("distributions", {
        "name": "distributions", "description": "every distribution", "missions": [
            "c_auv4_table2"], "guidance": ["pp"], "preset": ["paper"], "real": ["float"],
        "draws": 3, "seed": 2 ** 63 - 1, "base": {"sensors": {"seed": 5}}, "vary": {
            "plant.scale.*": {"normal": [1.0, 0.05]}, "plant.scale.m": {"uniform": [1, 1]},
            "actuators.rudder_tau_s": {"choice": [0.0, 0.2]},
            "initial_state.u": {"uniform": [0.0, 1.0]}}}))
    found["vehicle"].append(("radians", {**{k: v for k, v in vehicle.items()
                                            if k not in ("name", "about", "checks")},
                                         "bounds": {"F_T": [0.0, 200.0],
                                                    "delta2": [-0.2, 0.2],
                                                    "delta4": [-0.25, 0.25]}}))
    return {reader: tuple(items) for reader, items in found.items()}
