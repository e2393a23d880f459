"""Campaign files (docs/WORLD_AND_CAMPAIGN.md, "Campaign file"): reading and checking them, the
draws of the world, and the runs they make. Nothing here flies: :mod:`pyharness.campaign_runs`
flies the runs, :mod:`pyharness.campaign` writes a campaign's outputs.

``load_campaign(path)``
    parses and checks the campaign file; a breach raises :class:`CampaignError`
    ("FILE: FIELD: RULE"), and every run's mission (the mission file with ``base`` and the
    draw's ``vary`` values written into it) is checked by the mission checker and each of its
    runs prepared before anything runs (a bad world field names the campaign, the field and
    the rule). The file is read by :func:`pyharness.json_files.read` (UTF-8, no key twice, no
    lone surrogate, nested at most 64 deep); ``name`` is one folder name (out/<name>).
``draw_world(campaign, mission, draw)``
    the values of draw ``draw``: each vary field from its own generator seeded by
    ``SeedSequence([seed, draw, crc32(field)])``, the sensors' seed from
    ``SeedSequence([seed, draw])`` unless ``base`` sets it. A draw depends on (seed, draw) and the
    field only: not on the order of the runs, the other draws, the other fields, the machine or
    the process.
``run_specs(campaign)``
    one plain dict per run (mission document, guidance, preset, real, draw, the world drawn).
"""

from __future__ import annotations

import copy
import json
import math
import re
import zlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

import numpy as np

from pyharness import json_files, paths, runner, world
from pyharness.json_files import key_path, number_text, one_line
from pyharness.mission import (GUIDANCE_LAWS, PRESETS, MissionError, model_file, parse_mission,
                               resolve_file)
from pyharness.mission_files import is_file, known_campaigns, not_found

CAMPAIGN_FIELDS = ("name", "description", "missions", "guidance", "preset", "real", "draws",
                   "seed", "base", "vary")
CAMPAIGN_REQUIRED = ("name", "missions", "draws", "seed")
REAL_TYPES = ("double", "float")
DISTRIBUTIONS = ("uniform", "normal", "choice")
VARY_ROOTS = ("plant", "actuators", "sensors", "navigation", "current", "initial_state")
"""First component of a vary path: the world fields and the mission's current and initial
state."""
DRAWS_MAX = 1_000_000
SCALE_ALL = "plant.scale.*"
NAME_PATTERN = r"(?!\.\.?$)[^/\\\x00]*[^/\\\x00\s][^/\\\x00]*"
"""A campaign's name: the default output folder out/<name>, so one folder name (no '/', '\\'
or NUL, not '.' or '..'), not blank."""


class CampaignError(ValueError):
    """A campaign file breaks a rule; ``str()`` is ``"<file>: <field>: <rule>"``."""

    def __init__(self, file: str, field_path: str, rule: str) -> None:
        # one line whatever the file held: a key or value may carry a line break
        file, field_path, rule = one_line(file), one_line(field_path), one_line(rule)
        super().__init__(f"{file}: {field_path}: {rule}")
        self.file = file
        self.field = field_path
        self.rule = rule


@dataclass(frozen=True)
class MissionEntry:
    name: str                 # the mission's name (its "name" field)
    file: str                 # the file it was read from
    document: dict[str, Any]  # the parsed mission file


@dataclass(frozen=True)
class Campaign:
    file: str
    name: str
    description: str
    missions: tuple[MissionEntry, ...]
    guidance: tuple[str, ...]
    preset: tuple[str, ...]
    real: tuple[str, ...]
    draws: int
    seed: int
    base: dict[str, Any]
    vary: dict[str, tuple[str, tuple[Any, ...]]]  # path -> (distribution, parameters)


# ---- reading -----------------------------------------------------------------------------------
def resolve_mission(entry: str, campaign_dir: Path) -> Optional[Path]:
    """A mission file relative to the campaign file, else a mission shipped with the project
    (``<data dir>/<name>.json``, ``$AUVMPC_DATA_DIR`` first)."""
    candidate = (campaign_dir / entry)
    if is_file(candidate):
        return candidate
    stem = entry[:-5] if entry.endswith(".json") else entry
    if stem and "/" not in stem and "\\" not in stem and not stem.startswith("."):
        return paths.find_data_file(f"{stem}.json")
    return None


def _strings(fail: Callable[[str, str], CampaignError], where: str, value: Any,
             choices: Optional[Sequence[str]] = None) -> tuple[str, ...]:
    if not isinstance(value, list) or not value:
        raise fail(where, "must be a non-empty array of strings")
    for i, item in enumerate(value):
        if not isinstance(item, str):
            raise fail(f"{where}[{i}]", f"must be a string, not {item!r}")
        if choices is not None and item not in choices:
            raise fail(f"{where}[{i}]", f"must be one of {', '.join(map(repr, choices))}, "
                       f"not {item!r}")
    if len(set(value)) != len(value):
        raise fail(where, "an entry is given twice")
    return tuple(value)


def _number(fail: Callable[[str, str], CampaignError], where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(where, f"must be a finite number, not {value!r}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond the largest double
        number = math.inf
    if not math.isfinite(number):
        raise fail(where, f"must be a finite number, not {number_text(value)}")
    return number


def _distribution(fail: Callable[[str, str], CampaignError], where: str,
                  value: Any) -> tuple[str, tuple[Any, ...]]:
    if not isinstance(value, Mapping) or len(value) != 1:
        raise fail(where, "must be an object with exactly one of "
                   f"{', '.join(DISTRIBUTIONS)}, e.g. {{\"uniform\": [0.8, 1.2]}}")
    (kind, params), = value.items()
    at = f"{where}.{kind}"
    if kind not in DISTRIBUTIONS:
        raise fail(at, f"unknown distribution (known: {', '.join(DISTRIBUTIONS)})")
    if not isinstance(params, list):
        raise fail(at, "must be an array")
    if kind == "choice":
        if not params:
            raise fail(at, "must list at least one value")
        return kind, tuple(params)
    if len(params) != 2:
        raise fail(at, "must be [lo, hi]" if kind == "uniform" else "must be [mean, sigma]")
    a, b = (_number(fail, f"{at}[{i}]", v) for i, v in enumerate(params))
    if kind == "uniform" and not a <= b:
        raise fail(at, f"lo must be <= hi (got [{a:g}, {b:g}])")
    if kind == "uniform" and not math.isfinite(b - a):  # numpy draws nothing wider
        raise fail(at, f"hi - lo must be a finite number (got [{a:g}, {b:g}])")
    if kind == "normal" and b < 0.0:
        raise fail(f"{at}[1]", f"sigma must be >= 0 (got {b:g})")
    return kind, (a, b)


def parse_campaign(document: Any, file: str, campaign_dir: Path) -> Campaign:
    """Checks a parsed campaign document (see the module doc)."""
    def fail(where: str, rule: str) -> CampaignError:
        return CampaignError(file, where, rule)

    if not isinstance(document, Mapping):
        raise fail("(top level)", "must be an object")
    for key in document:
        if key not in CAMPAIGN_FIELDS:
            raise fail(key_path("", key), f"unknown field (known: {', '.join(CAMPAIGN_FIELDS)})")
    for key in CAMPAIGN_REQUIRED:
        if key not in document:
            raise fail(key, "missing required field")
    name = document["name"]
    if not isinstance(name, str) or not name.strip():
        raise fail("name", "must be a non-empty string")
    if not re.fullmatch(NAME_PATTERN, name):  # out/<name>: never outside out/, never a NUL
        raise fail("name", f"must be a folder name (the default output folder out/<name>): "
                   f"no '/', '\\' or NUL, not '.' or '..', not {name!r}")
    description = document.get("description", "")
    if not isinstance(description, str):
        raise fail("description", "must be a string")
    entries = _strings(fail, "missions", document["missions"])
    missions = []
    for i, entry in enumerate(entries):
        path = resolve_mission(entry, campaign_dir)
        if path is None:
            raise fail(f"missions[{i}]", f"no mission file {entry!r} relative to {campaign_dir} "
                       f"and no shipped mission of that name in {paths.data_dir()}")
        try:
            doc = json_files.read(path)
        except (OSError, json_files.Unreadable) as exc:
            raise fail(f"missions[{i}]", f"cannot read {path}: {exc}") from None
        if not isinstance(doc, dict) or "waypoints" not in doc:
            raise fail(f"missions[{i}]", f"{path} is not a mission file (no waypoints)")
        missions.append(MissionEntry(name=str(doc.get("name", path.stem)), file=str(path),
                                     document=doc))
    if len({m.name for m in missions}) != len(missions):
        raise fail("missions", "two missions have the same name")
    guidance = _strings(fail, "guidance", document.get("guidance", ["los"]), GUIDANCE_LAWS)
    preset = _strings(fail, "preset", document.get("preset", ["default"]), PRESETS)
    real = _strings(fail, "real", document.get("real", ["double"]), REAL_TYPES)
    draws = document["draws"]
    if isinstance(draws, bool) or not isinstance(draws, int) or not 1 <= draws <= DRAWS_MAX:
        raise fail("draws", f"must be an integer in 1..{DRAWS_MAX}, not {number_text(draws)}")
    seed = document["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2 ** 63:
        raise fail("seed", f"must be an integer in 0..2^63-1, not {number_text(seed)}")
    base = document.get("base", {})
    if not isinstance(base, Mapping):
        raise fail("base", "must be an object of mission-file world fields")
    for key in base:
        if key not in VARY_ROOTS:
            raise fail(key_path("base", key), f"not a world field (known: "
                       f"{', '.join(VARY_ROOTS)})")
    vary_doc = document.get("vary", {})
    if not isinstance(vary_doc, Mapping):
        raise fail("vary", "must be an object of dotted field paths")
    vary = {}
    for key, value in vary_doc.items():
        parts = key.split(".")
        if parts[0] not in VARY_ROOTS or len(parts) < 2 or not all(parts):
            raise fail(f"vary.{key or json.dumps(key)}", f"must be a dotted path into one of "
                       f"{', '.join(VARY_ROOTS)} (e.g. plant.scale.D_quad)")
        if "*" in key and key != SCALE_ALL:
            raise fail(f"vary.{key}", f"only {SCALE_ALL} may use '*'")
        vary[key] = _distribution(fail, f"vary.{key}", value)
    return Campaign(file=file, name=name, description=description, missions=tuple(missions),
                    guidance=guidance, preset=preset, real=real, draws=draws, seed=seed,
                    base=copy.deepcopy(dict(base)), vary=vary)


def load_campaign(path: str | Path, check_runs: bool = True) -> Campaign:
    """Reads and checks a campaign file; with @p check_runs every run's mission is checked too
    (so a bad world field is refused before anything runs)."""
    file = str(path)
    path = resolve_file(path, "campaigns")  # a shipped campaign by name, from any directory
    try:
        document = json_files.read(path)
    except FileNotFoundError:
        raise CampaignError(file, "(file)", not_found("campaigns", known_campaigns())) from None
    except json_files.Unreadable as exc:
        raise CampaignError(file, exc.field, exc.rule) from None
    campaign = parse_campaign(document, file, Path(path).resolve().parent)
    if check_runs:
        check_draws(campaign)
    return campaign


def check_draws(campaign: Campaign) -> None:
    """:func:`check_mission` of every mission and draw of @p campaign."""
    for entry in campaign.missions:
        for draw in range(campaign.draws):
            check_mission(campaign, entry, draw)


# ---- drawing -----------------------------------------------------------------------------------
def field_stream(seed: int, draw: int, field_path: str) -> np.random.Generator:
    """The generator of one vary field of one draw: (seed, draw, field) and nothing else."""
    return np.random.default_rng(np.random.SeedSequence(
        [seed, draw, zlib.crc32(field_path.encode("utf-8"))]))


def sensor_seed(seed: int, draw: int) -> int:
    """The 64-bit sensors.seed of draw @p draw."""
    words = np.random.SeedSequence([seed, draw]).generate_state(2, np.uint32)
    return int(words[0]) | (int(words[1]) << 32)


def _sample(rng: np.random.Generator, kind: str, params: tuple[Any, ...]) -> Any:
    if kind == "uniform":
        return float(rng.uniform(params[0], params[1]))
    if kind == "normal":
        return float(rng.normal(params[0], params[1]))
    return copy.deepcopy(params[int(rng.integers(len(params)))])


def scale_names(entry: MissionEntry, base: Mapping[str, Any]) -> list[str]:
    """The coefficients plant.scale.* draws: those of the plant's parameter file; none when
    there is no such file (the mission checker then refuses the model, naming it)."""
    plant = base.get("plant", {}) if isinstance(base.get("plant"), Mapping) else {}
    source = plant.get("model", entry.document.get("model", "c_auv4_surrogate"))
    if not isinstance(source, (str, Mapping)):
        return []
    try:
        if isinstance(source, str) and model_file(source) is None:  # a path, from its folder
            source = str((Path(entry.file).resolve().parent / source).resolve())
        return world.coefficient_names(source if isinstance(source, str) else dict(source))
    except (OSError, ValueError, RuntimeError):  # ParameterError is a ValueError
        return []


def draw_world(campaign: Campaign, entry: MissionEntry, draw: int) -> dict[str, Any]:
    """{dotted path: value} of draw @p draw (sorted by path), sensors.seed included."""
    values: dict[str, Any] = {}
    for path, (kind, params) in campaign.vary.items():
        if path == SCALE_ALL:
            for name in scale_names(entry, campaign.base):
                full = f"plant.scale.{name}"
                if full not in campaign.vary:  # an explicit entry wins
                    values[full] = _sample(field_stream(campaign.seed, draw, full), kind, params)
        else:
            values[path] = _sample(field_stream(campaign.seed, draw, path), kind, params)
    sensors = campaign.base.get("sensors")
    if "sensors.seed" not in values and not (isinstance(sensors, Mapping) and "seed" in sensors):
        values["sensors.seed"] = sensor_seed(campaign.seed, draw)
    return dict(sorted(values.items()))


def _merge(target: dict[str, Any], source: Mapping[str, Any]) -> None:
    for key, value in source.items():
        if isinstance(value, Mapping) and isinstance(target.get(key), dict):
            _merge(target[key], value)
        else:
            target[key] = copy.deepcopy(value)


def mission_document(campaign: Campaign, entry: MissionEntry,
                     drawn: Mapping[str, Any]) -> dict[str, Any]:
    """The mission file of one run: the mission, then base, then the drawn values. A drawn
    value under a field the mission or base gives as no object is not written: the mission
    checker refuses that field (replacing it would accept a base of "sensors": [5])."""
    doc = copy.deepcopy(entry.document)
    _merge(doc, campaign.base)
    for path, value in drawn.items():
        node = doc
        parts = path.split(".")
        for part in parts[:-1]:
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                break
            node = child
        else:
            node[parts[-1]] = value
    return doc


def check_mission(campaign: Campaign, entry: MissionEntry, draw: int) -> None:
    """The mission checker on draw @p draw's mission, and each of its runs prepared as the
    mission command prepares them (every real type, preset and guidance law: the library's
    validators and the pre-flight check of that build), so that a campaign the check passes
    flies; a breach is a CampaignError naming the campaign file and the mission."""
    drawn = draw_world(campaign, entry, draw)
    doc = mission_document(campaign, entry, drawn)
    try:
        mission = parse_mission(json.dumps(doc), f"{entry.file} (draw {draw})",
                                base_dir=Path(entry.file).resolve().parent)
        for real in campaign.real:
            for preset in campaign.preset:
                for law in campaign.guidance:
                    runner.prepare(mission, law, preset, real)
    except MissionError as exc:
        top = exc.field.split(".")[0].split("[")[0]
        if any(exc.field == p or exc.field.startswith(p + ".") for p in drawn):
            origin = "vary." + exc.field
        elif top in campaign.base:
            origin = "base." + exc.field
        else:
            origin = f"missions ({entry.file}): {exc.field}"
        raise CampaignError(campaign.file, origin, f"mission {entry.name}, draw {draw}: "
                            f"{exc.field}: {exc.rule}") from None


# ---- runs --------------------------------------------------------------------------------------
def run_key(mission: str, guidance: str, preset: str, real: str, draw: int) -> str:
    return f"{mission}/{guidance}/{preset}/{real}/{draw:06d}"


def run_specs(campaign: Campaign) -> list[dict[str, Any]]:
    """Every run of the campaign, as plain (picklable, JSON-able) dicts, sorted by key."""
    specs: list[dict[str, Any]] = []
    for entry in campaign.missions:
        for draw in range(campaign.draws):
            drawn = draw_world(campaign, entry, draw)
            doc = mission_document(campaign, entry, drawn)
            for real in campaign.real:
                for preset in campaign.preset:
                    for law in campaign.guidance:
                        specs.append({"key": run_key(entry.name, law, preset, real, draw),
                                      "mission": entry.name, "file": entry.file,
                                      "document": doc, "guidance": law, "preset": preset,
                                      "real": real, "draw": draw, "world": drawn})
    specs.sort(key=lambda s: str(s["key"]))
    return specs
