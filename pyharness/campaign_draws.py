"""The distributions of a campaign file and the seeded streams they are drawn from, shared by
the world's ``vary`` fields (:mod:`pyharness.campaign_file`) and the mission generators
(:mod:`pyharness.campaign_generators`), so that both draw alike: a value of draw i depends on
(seed, i) and the name of what is drawn, nothing else.

``CampaignError``
    the refusal of a campaign file, ``"FILE: FIELD: RULE"``;
``distribution(fail, where, value)``
    a checked ``{"uniform": [lo, hi]}``, ``{"normal": [mean, sigma]}`` or
    ``{"choice": [a, ...]}`` as ``(kind, parameters)``;
``field_stream(seed, draw, name)``
    the generator of one drawn name of one draw, ``SeedSequence([seed, draw, crc32(name)])``;
``sample(rng, kind, parameters)``
    one value of a distribution.
"""

from __future__ import annotations

import copy
import math
import zlib
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from pyharness.json_files import FileRuleError, number_text

DISTRIBUTIONS = ("uniform", "normal", "choice")


class CampaignError(FileRuleError):
    """A campaign file breaks a rule; ``str()`` is ``"<file>: <field>: <rule>"``."""


Fail = Callable[[str, str], CampaignError]
"""Makes the refusal of one field of the file being read: ``fail(field, rule)``."""


def number(fail: Fail, where: str, value: Any) -> float:
    """A finite JSON number (not a boolean; an integer beyond the largest double is not)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(where, f"must be a finite number, not {value!r}")
    try:
        result = float(value)
    except OverflowError:  # an integer beyond the largest double
        result = math.inf
    if not math.isfinite(result):
        raise fail(where, f"must be a finite number, not {number_text(value)}")
    return result


def distribution(fail: Fail, where: str, value: Any) -> tuple[str, tuple[Any, ...]]:
    """The checked distribution @p value at @p where: (kind, parameters)."""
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
    a, b = (number(fail, f"{at}[{i}]", v) for i, v in enumerate(params))
    if kind == "uniform" and not a <= b:
        raise fail(at, f"lo must be <= hi (got [{a:g}, {b:g}])")
    if kind == "uniform" and not math.isfinite(b - a):  # numpy draws nothing wider
        raise fail(at, f"hi - lo must be a finite number (got [{a:g}, {b:g}])")
    if kind == "uniform":  # -0.0 + 0.0 is 0.0: numpy refuses [0, -0] (high - low has a sign)
        a, b = a + 0.0, b + 0.0
    if kind == "normal" and b < 0.0:
        raise fail(f"{at}[1]", f"sigma must be >= 0 (got {b:g})")
    return kind, (a, b)


def field_stream(seed: int, draw: int, name: str) -> np.random.Generator:
    """The generator of one drawn @p name of one draw: (seed, draw, name) and nothing else."""
    return np.random.default_rng(np.random.SeedSequence(
        [seed, draw, zlib.crc32(name.encode("utf-8"))]))


def sensor_seed(seed: int, draw: int) -> int:
    """The 64-bit sensors.seed of draw @p draw."""
    words = np.random.SeedSequence([seed, draw]).generate_state(2, np.uint32)
    return int(words[0]) | (int(words[1]) << 32)


def sample(rng: np.random.Generator, kind: str, params: tuple[Any, ...]) -> Any:
    """One value of the distribution (kind, params): a float for uniform and normal, a copy of
    one of the values for choice."""
    if kind == "uniform":
        return float(rng.uniform(params[0], params[1]))
    if kind == "normal":
        return float(rng.normal(params[0], params[1]))
    return copy.deepcopy(params[int(rng.integers(len(params)))])
