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
``draw_mission(campaign, entry, draw)``
    the mission of one draw: a file's, or the one its generator entry lays out from the
    parameters drawn for it (:mod:`pyharness.campaign_generators`, seeded per draw like a vary
    field), then ``base`` and the draw's ``vary`` values written into it.
``run_specs(campaign)``
    one plain dict per run (mission document, guidance, preset, real, draw, the world drawn,
    and for a generated mission the generator's record).

``missions`` holds mission files (strings) and generator entries (objects, checked by
:func:`pyharness.campaign_generators.parse_entry`); a generated mission is checked by the
same mission checker as a file, every draw, before anything runs.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from pyharness import campaign_generators as generators
from pyharness import json_files, paths, runner, world
from pyharness.campaign_draws import DISTRIBUTIONS as DISTRIBUTIONS
from pyharness.campaign_draws import CampaignError as CampaignError
from pyharness.campaign_draws import Fail
from pyharness.campaign_draws import distribution as _distribution
from pyharness.campaign_draws import field_stream as field_stream
from pyharness.campaign_draws import sample as _sample
from pyharness.campaign_draws import sensor_seed as sensor_seed
from pyharness.json_files import key_path, number_text
from pyharness.mission import (GUIDANCE_LAWS, PRESETS, MissionError, model_file, parse_mission,
                               resolve_file)
from pyharness.mission_files import is_file, known_campaigns, not_found

CAMPAIGN_FIELDS = ("name", "description", "missions", "guidance", "preset", "real", "draws",
                   "seed", "base", "vary")
CAMPAIGN_REQUIRED = ("name", "missions", "draws", "seed")
REAL_TYPES = ("double", "float")
VARY_ROOTS = ("plant", "actuators", "sensors", "navigation", "current", "initial_state")
"""First component of a vary path: the world fields and the mission's current and initial
state."""
DRAWS_MAX = 1_000_000
SCALE_ALL = "plant.scale.*"
NAME_PATTERN = r"(?!\.\.?$)[^/\\\x00]*[^/\\\x00\s][^/\\\x00]*"
"""A campaign's name: the default output folder out/<name>, so one folder name (no '/', '\\'
or NUL, not '.' or '..'), not blank."""


@dataclass(frozen=True)
class MissionEntry:
    name: str                 # the mission's name (its "name" field), or the generator entry's
    file: str                 # the file it was read from (generated: the campaign file)
    document: dict[str, Any]  # the parsed mission file ({} for a generator entry)
    where: str = "missions"   # its field of the campaign file, "missions[1]"
    generator: Optional[generators.GeneratorEntry] = None  # None: a mission file

    @property
    def mission_class(self) -> str:
        """"file", or the generator's name: what the report groups missions by."""
        return "file" if self.generator is None else self.generator.generator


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


def _strings(fail: Fail, where: str, value: Any,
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


def _mission_file(fail: Fail, where: str, entry: str, campaign_dir: Path) -> MissionEntry:
    path = resolve_mission(entry, campaign_dir)
    if path is None:
        raise fail(where, f"no mission file {entry!r} relative to {campaign_dir} "
                   f"and no shipped mission of that name in {paths.data_dir()}")
    try:
        doc = json_files.read(path)
    except (OSError, json_files.Unreadable) as exc:
        raise fail(where, f"cannot read {path}: {exc}") from None
    if not isinstance(doc, dict) or "waypoints" not in doc:
        raise fail(where, f"{path} is not a mission file (no waypoints)")
    return MissionEntry(name=str(doc.get("name", path.stem)), file=str(path), document=doc,
                        where=where)


def _missions(fail: Fail, value: Any, file: str, campaign_dir: Path) -> tuple[MissionEntry, ...]:
    """The missions: each a file (a string) or a generator entry (an object)."""
    if not isinstance(value, list) or not value:
        raise fail("missions", "must be a non-empty array of mission files (strings) or "
                   "generator entries (objects)")
    texts = [item for item in value if isinstance(item, str)]
    if len(set(texts)) != len(texts):
        raise fail("missions", "an entry is given twice")
    missions = []
    for i, item in enumerate(value):
        where = f"missions[{i}]"
        if isinstance(item, str):
            missions.append(_mission_file(fail, where, item, campaign_dir))
        elif isinstance(item, Mapping):
            entry = generators.parse_entry(fail, where, item)
            # no file of its own: a relative path it may hold starts from the campaign's folder
            missions.append(MissionEntry(name=entry.name, file=str(campaign_dir / Path(file).name),
                                         document={}, where=where, generator=entry))
        else:
            raise fail(where, "must be a mission file (a string) or a generator entry (an "
                       f"object such as {{\"generator\": \"survey\"}}), not {item!r}")
    if len({m.name for m in missions}) != len(missions):
        raise fail("missions", "two missions have the same name (give a generator entry a "
                   "\"name\" of its own)")
    return tuple(missions)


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
    missions = _missions(fail, document["missions"], file, campaign_dir)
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


def mission_document(campaign: Campaign, entry: MissionEntry, drawn: Mapping[str, Any],
                     mission: Optional[Mapping[str, Any]] = None) -> dict[str, Any]:
    """The mission file of one run: the mission (@p mission, else the entry's file), then base,
    then the drawn values. A drawn value under a field the mission or base gives as no
    object is not written: the mission checker refuses that field (replacing it would accept a
    base of "sensors": [5])."""
    doc = copy.deepcopy(dict(entry.document if mission is None else mission))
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


@dataclass(frozen=True)
class Draw:
    """The mission of one draw of one entry, as every run of that draw flies it."""

    document: dict[str, Any]             # the complete mission file
    world: dict[str, Any]                # the vary values drawn (sensors.seed included)
    generator: Optional[dict[str, Any]]  # a generated mission's record (None: a file)


def draw_mission(campaign: Campaign, entry: MissionEntry, draw: int) -> Draw:
    """Draw @p draw of @p entry: its mission (generated, or the file), base and vary on it. A
    generator's draw it cannot lay out is a CampaignError naming its parameter."""
    drawn = draw_world(campaign, entry, draw)
    if entry.generator is None:
        return Draw(mission_document(campaign, entry, drawn), drawn, None)

    def fail(where: str, rule: str) -> CampaignError:
        return CampaignError(campaign.file, where, rule)

    made = generators.generate(entry.generator, campaign.seed, draw, fail)
    return Draw(mission_document(campaign, entry, drawn, made.document), drawn,
                made.record(entry.generator))


def _origin(campaign: Campaign, entry: MissionEntry, drawn: Mapping[str, Any],
            field_path: str) -> str:
    """The campaign field a refusal of the mission field @p field_path comes from."""
    top = field_path.split(".")[0].split("[")[0]
    if any(field_path == p or field_path.startswith(p + ".") for p in drawn):
        return "vary." + field_path
    if top in campaign.base:
        return "base." + field_path
    if entry.generator is not None:
        param = generators.param_of(field_path)
        return entry.where + (f".params.{param}" if param else "")
    return f"missions ({entry.file}): {field_path}"


def check_mission(campaign: Campaign, entry: MissionEntry, draw: int) -> None:
    """The mission checker on draw @p draw's mission, and each of its runs prepared as the
    mission command prepares them (every real type, preset and guidance law: the library's
    validators and the pre-flight check of that build), so that a campaign the check passes
    flies; a breach is a CampaignError naming the campaign file and the mission (a generated
    one: its entry and the parameter)."""
    made = draw_mission(campaign, entry, draw)
    try:
        mission = parse_mission(json.dumps(made.document), f"{entry.file} (draw {draw})",
                                base_dir=Path(entry.file).resolve().parent)
        for real in campaign.real:
            for preset in campaign.preset:
                for law in campaign.guidance:
                    runner.prepare(mission, law, preset, real)
    except MissionError as exc:
        what = "generated mission" if entry.generator is not None else "mission"
        raise CampaignError(campaign.file, _origin(campaign, entry, made.world, exc.field),
                            f"{what} {entry.name}, draw {draw}: {exc.field}: {exc.rule}") \
            from None


# ---- runs --------------------------------------------------------------------------------------
def run_key(mission: str, guidance: str, preset: str, real: str, draw: int) -> str:
    return f"{mission}/{guidance}/{preset}/{real}/{draw:06d}"


def run_specs(campaign: Campaign) -> list[dict[str, Any]]:
    """Every run of the campaign, as plain (picklable, JSON-able) dicts, sorted by key; a
    generated mission's spec also holds its generator record."""
    specs: list[dict[str, Any]] = []
    for entry in campaign.missions:
        for draw in range(campaign.draws):
            made = draw_mission(campaign, entry, draw)
            for real in campaign.real:
                for preset in campaign.preset:
                    for law in campaign.guidance:
                        spec = {"key": run_key(entry.name, law, preset, real, draw),
                                "mission": entry.name, "file": entry.file,
                                "document": made.document, "guidance": law, "preset": preset,
                                "real": real, "draw": draw, "world": made.world}
                        if made.generator is not None:
                            spec["generator"] = made.generator
                        specs.append(spec)
    specs.sort(key=lambda s: str(s["key"]))
    return specs
