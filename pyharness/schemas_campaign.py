"""The JSON Schema of a campaign file (docs/WORLD_AND_CAMPAIGN.md, "Campaign file"), its
generator entries included (each generator's parameters from
:func:`pyharness.campaign_generators.generators`); part of :mod:`pyharness.schemas`."""

from __future__ import annotations

import json
from typing import Any

from pyharness import campaign_file, mission, world
from pyharness import campaign_generators as generators
from pyharness.schema_blocks import (
    clean, current_schema, file_name, head, initial_state_schema, integer, record)

def _param_value(param: generators.Param) -> dict[str, Any]:
    """The schema of one constant value of a generator parameter (its kind and range)."""
    if param.kind == "choice":
        return {"enum": list(param.choices)}
    out: dict[str, Any] = {"type": param.kind}
    if param.low is not None:
        out["exclusiveMinimum" if param.low_open else "minimum"] = clean(param.low)
    if param.high is not None:
        out["maximum"] = clean(param.high)
    return out


def _param_schema(param: generators.Param) -> dict[str, Any]:
    """A parameter: a constant, or a distribution whose bounds (a normal's mean) are values of
    it; a choice parameter draws from a choice only."""
    value = _param_value(param)
    pair = {"type": "array", "minItems": 2, "maxItems": 2}
    dists: dict[str, Any] = {"choice": {"type": "array", "description": "values to choose "
                                        "from, each drawn with equal odds", "items": value,
                                        "minItems": 1}}
    if param.kind != "choice":
        dists = {"uniform": {**pair, "description": "[lo, hi], lo <= hi (a count: every "
                             "integer of [lo, hi] alike)", "prefixItems": [value, value]},
                 "normal": {**pair, "description": "[mean, sigma], sigma >= 0 (a count: "
                            "rounded; a draw outside the range is refused)",
                            "prefixItems": [{**value, "type": "number"},
                                            {"type": "number", "minimum": 0}]},
                 **dists}
    unit = f"{param.unit}, " if param.unit else ""
    per = {"leg": " (one value per leg)", "turn": " (one value per turn)"}.get(param.per, "")
    default = param.default if not isinstance(param.default, float) else clean(param.default)
    return {"description": f"{unit}{param.meaning}{per}; default {json.dumps(default)}",
            "anyOf": [value, {"type": "object", "description": "a distribution",
                              "minProperties": 1, "maxProperties": 1,
                              "additionalProperties": False, "properties": dists}]}


def generator_schema(gen: generators.Generator) -> dict[str, Any]:
    """A generator entry of a campaign's missions (pyharness.campaign_generators)."""
    names = [p.name for p in gen.params]
    params = record(f"the {gen.name} generator's parameters, each a constant or a "
                    "distribution drawn every draw; a missing one takes its default",
                    {p.name: _param_schema(p) for p in gen.params}, names)
    return record(f"a mission generator: {gen.meaning}", {
        "generator": {"const": gen.name, "description": "the generator"},
        "name": {"type": "string", "pattern": "\\S", "description": "the missions' name in "
                 f"runs and summary groups (default \"{gen.name}\"); distinct in the campaign"},
        "description": {"type": "string", "description": "free text"},
        "params": params}, generators.ENTRY_FIELDS, generators.ENTRY_REQUIRED)


def campaign_schema() -> dict[str, Any]:
    roots = "|".join(campaign_file.VARY_ROOTS)
    distribution = {"description": "a distribution: uniform [lo, hi], normal [mean, sigma] or "
                    "choice [a, b, ...]", "type": "object", "minProperties": 1,
                    "maxProperties": 1, "additionalProperties": False, "properties": {
                        "uniform": {"type": "array", "description": "[lo, hi], lo <= hi",
                                    "prefixItems": [{"type": "number"}, {"type": "number"}],
                                    "minItems": 2, "maxItems": 2},
                        "normal": {"type": "array", "description": "[mean, sigma], sigma >= 0",
                                   "prefixItems": [{"type": "number"},
                                                   {"type": "number", "minimum": 0}],
                                   "minItems": 2, "maxItems": 2},
                        "choice": {"type": "array", "description": "the values to choose from",
                                   "minItems": 1}}}

    def strings(description: str, choices: Any = None) -> dict[str, Any]:
        item: dict[str, Any] = {"type": "string"}
        if choices is not None:
            item["enum"] = list(choices)
        return {"type": "array", "description": description, "items": item, "minItems": 1,
                "uniqueItems": True}

    world_ref = {key: {"$ref": f"{file_name('world')}#/$defs/{key}"}
                 for key in world.WORLD_FIELDS}
    base = record("world fields applied to every run (merged into each mission)", {
        **world_ref, "current": current_schema(partial=True),
        "initial_state": initial_state_schema()}, campaign_file.VARY_ROOTS)
    props = {
        "name": {"type": "string", "description": "the campaign's name (default output "
                 "folder out/<name>): one folder name, not blank",
                 "pattern": f"^{campaign_file.NAME_PATTERN}$"},
        "description": {"type": "string", "description": "free text"},
        "missions": {"type": "array", "description": "mission files (relative to the "
                     "campaign file), names of missions shipped with the project, or generator "
                     "entries (missions drawn from a distribution every draw)",
                     "items": {"anyOf": [{"type": "string"}, *(
                         generator_schema(g) for g in generators.generators().values())]},
                     "minItems": 1, "uniqueItems": True},
        "guidance": strings("guidance laws, each flown for every draw", mission.GUIDANCE_LAWS),
        "preset": strings("presets, each flown for every draw", mission.PRESETS),
        "real": strings("real types, each flown for every draw", campaign_file.REAL_TYPES),
        "draws": integer("number of random worlds", 1, campaign_file.DRAWS_MAX),
        "seed": integer("draw i uses a seed derived from (seed, i) only", 0, 2 ** 63 - 1),
        "base": base,
        "vary": {"type": "object", "description": "dotted field paths, each with a "
                 f"distribution; {campaign_file.SCALE_ALL} draws every coefficient",
                 "propertyNames": {"pattern": f"^(?:plant\\.scale\\.\\*|(?:{roots})"
                                   "(?:\\.[^.*]+)+)$"},
                 "additionalProperties": distribution},
    }
    out = head("campaign", "auvmpc Monte-Carlo campaign file",
               "Many missions in many worlds (docs/WORLD_AND_CAMPAIGN.md, \"Campaign file\"): "
               "every draw for every mission x guidance x preset x real type.")
    out.update(record(out["description"], props, campaign_file.CAMPAIGN_FIELDS,
                      campaign_file.CAMPAIGN_REQUIRED))
    return out
