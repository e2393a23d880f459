"""The documents of the file readers' fuzz (issue 25) and what a reader answers to one of them.

The readers are the mission reader (:func:`pyharness.mission.load_mission`, then
:func:`pyharness.runner.prepare` as the mission command runs it before flying: the pre-flight
check is where reading ends), the campaign reader (:func:`pyharness.campaign_file.load_campaign`
and the check of its first :data:`CAMPAIGN_DRAWS_CHECKED` draws, as the campaign command runs it)
and the vehicle reader (:func:`pyharness.params.read_vehicle`, a parameter file of
``data/c_auv4_surrogate.json``'s shape). Every document must be accepted, or refused with the
reader's own error whose message is one line ``FILE: FIELD: RULE``; anything else is a finding
(:func:`judge`).

The documents (hypothesis strategies, :func:`documents`): random JSON of every type and nesting,
numbers at the edges of what a float or an int holds, text that is not JSON, bytes that are not
UTF-8, deep nesting, long arrays; and mutations of every valid example the project ships
(:func:`pyharness.reader_fuzz_seeds.seeds`: ``data/``, ``data/campaigns/``, the JSON examples of the README and ``docs/``,
and the shipped files combined as the tests combine them) with keys deleted, inserted, replaced,
given twice, values of the wrong type and numbers set to edge values, sometimes with a second
file next to it (a vehicle a mission names by path, a mission a campaign names).

Used by ``tests/python/test_reader_fuzz.py`` (a bounded run) and ``tools/fuzz_readers.py``
(100,000+ documents with a watchdog). Needs hypothesis (the ``test`` extra); nothing else in the
package imports this module.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import time
import traceback
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Union

from hypothesis import strategies as st

from pyharness import campaign_file, fields, params, runner
from pyharness.checker import MissionError
from pyharness.mission import library_limits, load_mission
from pyharness.native import load
from pyharness.reader_fuzz_seeds import READERS, seeds  # noqa: F401 (READERS: the API)

MAIN_FILE = {"mission": "fuzz_mission.json", "campaign": "fuzz_campaign.json",
             "vehicle": "fuzz_vehicle.json"}
"""The file each reader is given (in a folder of its own)."""
VEHICLE_SIBLING = "vehicle.json"
MISSION_SIBLING = "mission.json"
CAMPAIGN_DRAWS_CHECKED = 2
"""Draws of a campaign checked per document: each draw is the same check on other numbers, and
a campaign of a million draws takes the command that long to check (it flies far longer)."""


# ---- documents ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Document:
    """One document for one reader: the bytes of its file and of the files next to it."""

    reader: str
    text: bytes
    siblings: tuple[tuple[str, bytes], ...] = ()
    origin: str = ""
    """What made it (the seed and the mutations), for a report."""


@dataclass(frozen=True)
class Literal:
    """A number written as given (an integer of 5000 digits, ``-0``, ``1e400``)."""

    text: str


class Pairs(list[tuple[str, Any]]):
    """A JSON object as its key/value pairs in order, so that a key can be given twice."""


def dump(value: Any, ascii_only: bool = True) -> str:
    """JSON text of @p value, which may hold :class:`Literal` and :class:`Pairs` and
    non-finite floats (written as JSON's NaN / Infinity extension, as Python reads it)."""
    if isinstance(value, Literal):
        return value.text
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    if value is None or isinstance(value, (bool, int, float)):
        return json.dumps(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=ascii_only)
    if isinstance(value, Mapping) or isinstance(value, Pairs):
        items = value if isinstance(value, Pairs) else list(value.items())
        return "{" + ", ".join(f"{json.dumps(k, ensure_ascii=ascii_only)}: "
                               f"{dump(v, ascii_only)}" for k, v in items) + "}"
    return "[" + ", ".join(dump(v, ascii_only) for v in value) + "]"


def encode(text: str) -> bytes:
    """UTF-8 bytes of @p text; a lone surrogate written raw becomes bytes no UTF-8 decoder
    takes (what a broken editor writes)."""
    return text.encode("utf-8", "surrogatepass")


# ---- values ------------------------------------------------------------------------------------
EDGE_NUMBERS: tuple[Any, ...] = (
    0, -0.0, 1, -1, 0.5, 2, 1e308, -1e308, 1.7976931348623157e308, 1e-320, -1e-320, 5e-324,
    2.2250738585072014e-308, 10 ** 400, -(10 ** 400), 2 ** 31 - 1, 2 ** 31, -(2 ** 31) - 1,
    2 ** 53 + 1, 2 ** 63 - 1, 2 ** 63, 2 ** 64 - 1, 2 ** 64, 1e16, 1e-7, 65536.0, 1e12,
    1e12 + 1, 3.4028235e38, 3.5e38, 1.4e-45, 1e7, 1e6, 1e30, math.nan, math.inf, -math.inf,
    Literal("-0"), Literal("1e400"), Literal("-1e400"), Literal("1E-400"), Literal("9" * 5000),
    Literal("-" + "1" * 4301), Literal("0." + "0" * 400 + "1"), Literal("1" + "0" * 4300))
"""Numbers where floats and ints end: zeros, the largest and smallest doubles and floats,
subnormals, C int and 64-bit edges, integers too large for a double (or for Python's default
int-from-text limit of 4300 digits), NaN and infinities."""

EDGE_STRINGS: tuple[str, ...] = (
    "", " ", "0", "1", "1e3", "NaN", "true", "null", "\n", "a\nb", "\r", "\x00", "a\x00b",
    "\ud800", "\udfff", "\u2028", "\x85", "\U0001d11e", "\u00e9", "\ufeff", "$\\frac{", "%s",
    "{}", "../../etc", "/", ".", "..", "~", "~nosuchuser/v.json", "a" * 5000, "/dev/null",
    VEHICLE_SIBLING, MISSION_SIBLING, "c_auv4_surrogate", "c_auv4_surrogate.json",
    "c_auv4_table2", "c_auv4_table2.json", "data/c_auv4_table2.json", "m1_model_mismatch",
    "los", "pp", "both", "default", "paper", "double", "float", "none", "builtin", "path",
    "straight", "uniform", "normal", "choice", "plant.scale.*", "plant.scale.m",
    "current.speed", "sensors.seed", "initial_state.u")
"""Strings that have broken readers elsewhere: control characters, lone surrogates, line
separators, paths, and every name a field takes (so that a replacement is sometimes valid)."""

_field_names = sorted({
    *fields.keys(), *fields.keys("weights"), *fields.keys("navigation"),
    "name", "description", "acceptance_radius", "current", "initial_state", "waypoints",
    "duration", "model", "controller", "plant", "actuators", "sensors", "navigation", "speed",
    "direction_deg", "x", "y", "t", "psi_deg", "u", "v", "r", "scale", "thrust_gain",
    "rudder_rate_deg_s", "rudder_tau_s", "thrust_tau_s", "seed", "state_noise", "position_fix",
    "heading", "yaw_rate", "dvl", "position_m", "heading_deg", "velocity_m_s",
    "yaw_rate_deg_s", "sigma_m", "period_s", "dropout", "sigma_deg", "bias_deg",
    "sigma_deg_s", "sigma_m_s", "filter", *campaign_file.CAMPAIGN_FIELDS, "uniform", "normal",
    "choice", "plant.scale.*", "plant.scale.D_quad", "current.speed", "rho", "m", "Iz",
    "D_quad", "bounds", "F_T", "delta2_deg", "delta4_deg", "F_T_deg", "delta2", "about",
    "checks"})

keys = st.one_of(st.sampled_from(_field_names), st.sampled_from(EDGE_STRINGS),
                 st.text(max_size=12))
numbers = st.one_of(st.sampled_from(EDGE_NUMBERS), st.integers(),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.integers(min_value=-(2 ** 70), max_value=2 ** 70))
strings = st.one_of(st.sampled_from(EDGE_STRINGS), st.text(max_size=30),
                    st.text(st.characters(codec="utf-8"), max_size=10))
scalars = st.one_of(st.none(), st.booleans(), numbers, strings)


def _pairs(children: st.SearchStrategy[Any]) -> st.SearchStrategy[Pairs]:
    """An object that gives a key twice."""
    return st.builds(lambda items, key: Pairs([*items, (key, items[0][1] if items else None),
                                               *items[:1]] if items else [(key, 1), (key, 2)]),
                     st.lists(st.tuples(keys, children), max_size=4), keys)


values = st.recursive(scalars, lambda children: st.one_of(
    st.lists(children, max_size=6), st.dictionaries(keys, children, max_size=6),
    _pairs(children)), max_leaves=12)
"""Any JSON value, objects with a key given twice among them."""


LONGEST = 1_000_000
"""Items of the longest array of :func:`random_documents` and of a perturbation (of scalars;
of objects a hundredth): 26 MB of waypoints, over the readers' 16 MiB, refused unread."""


# ---- mutations of a parsed document ------------------------------------------------------------
JsonPath = tuple[Union[str, int], ...]


def _paths(value: Any, here: JsonPath = ()) -> list[JsonPath]:
    """Every place in @p value (the whole document included), in document order."""
    out = [here]
    if isinstance(value, dict):
        for key, item in value.items():
            out += _paths(item, (*here, key))
    elif isinstance(value, list) and not isinstance(value, Pairs):  # pairs are a leaf
        for i, item in enumerate(value):
            out += _paths(item, (*here, i))
    return out


def _get(value: Any, path: JsonPath) -> Any:
    for step in path:
        value = value[step]
    return value


def _set(document: Any, path: JsonPath, new: Any) -> Any:
    """@p document with the value at @p path replaced (the document itself when @p path is
    the top level)."""
    if not path:
        return new
    _get(document, path[:-1])[path[-1]] = new
    return document


def _delete(document: Any, path: JsonPath) -> Any:
    if path:
        parent = _get(document, path[:-1])
        del parent[path[-1]]
    return document


def _perturbed(value: Any) -> st.SearchStrategy[Any]:
    """Values near @p value or of its kind at an edge."""
    if isinstance(value, bool):
        return st.sampled_from([not value, int(value), str(value).lower(), None])
    if isinstance(value, int):  # integer arithmetic: an int may be beyond any float
        near: list[Any] = [-value, value + 1, value - 1, value * 10 ** 10, value // 10 ** 10,
                           str(value), [value]]
        if abs(value) < 2 ** 1000:
            near.append(float(value))
        return st.one_of(st.sampled_from(near), st.sampled_from(EDGE_NUMBERS))
    if isinstance(value, float):
        near = [-value, value * (1 + 1e-9), value * 1e10, value / 1e10, value + 1,
                repr(value), [value]]
        if math.isfinite(value):
            near.append(int(value))
        return st.one_of(st.sampled_from(near), st.sampled_from(EDGE_NUMBERS))
    if isinstance(value, str):
        return st.one_of(st.sampled_from(["", value * 50, value.upper(), value + "\n",
                                          value + "\ud800", " " + value, value + ".json"]),
                         st.sampled_from(EDGE_STRINGS))
    if isinstance(value, list) and not isinstance(value, Pairs):
        # longer, but never past LONGEST items: two perturbations of Table 2's waypoints
        # multiplied them to 17 million (645 MB, minutes to write and to read)
        most = LONGEST // 100 if any(isinstance(v, (dict, list)) for v in value) else LONGEST
        times = max(1, most // max(1, len(value)))
        return st.sampled_from([[], value + value, value * min(1000, times), value[:1],
                                value[1:], value[::-1], [value], value[:1] * min(LONGEST, times)])
    if isinstance(value, dict):
        return st.sampled_from([{}, [value], list(value.values()), Pairs(value.items()),
                                Pairs([*value.items(), *list(value.items())[:1]])])
    return scalars


def _swapped(value: Any) -> Any:
    """@p value as another JSON type."""
    if isinstance(value, dict):
        return list(value.values())
    if isinstance(value, list) and not isinstance(value, Pairs):
        return {str(i): item for i, item in enumerate(value)}
    if isinstance(value, str):
        return len(value)
    if isinstance(value, (bool, int, float)) or value is None:
        return dump(value)
    return None


MUTATIONS = ("delete", "replace", "perturb", "swap", "insert", "twice")


@st.composite
def _mutation(draw: st.DrawFn, document: Any) -> tuple[Any, str]:
    """@p document with one mutation (a copy), and its description."""
    document = copy.deepcopy(document)
    path = draw(st.sampled_from(_paths(document)))
    target = _get(document, path)
    operation = draw(st.sampled_from(MUTATIONS))
    where = ".".join(map(str, path)) or "(top)"
    if operation == "delete" and path:
        return _delete(document, path), f"delete {where}"
    if operation == "replace":
        return _set(document, path, draw(values)), f"replace {where}"
    if operation == "perturb":
        return _set(document, path, draw(_perturbed(target))), f"perturb {where}"
    if operation == "swap":
        return _set(document, path, _swapped(target)), f"swap {where}"
    if operation == "insert" and isinstance(target, dict):
        target[draw(keys)] = draw(values)
        return document, f"insert into {where}"
    if operation == "insert" and isinstance(target, list):
        item = draw(st.sampled_from(target)) if target else draw(values)
        target.insert(draw(st.integers(0, len(target))), copy.deepcopy(item))
        return document, f"insert into {where}"
    if operation == "twice" and isinstance(target, dict) and target:
        key = draw(st.sampled_from(sorted(target)))
        again = draw(st.one_of(st.just(target[key]), values))
        return _set(document, path, Pairs([*target.items(), (key, again)])), f"twice {where}"
    return _set(document, path, draw(values)), f"replace {where}"


def _mutated(draw: st.DrawFn, document: Any, at_most: int) -> tuple[Any, list[str]]:
    done: list[str] = []
    for _ in range(draw(st.integers(1, at_most))):
        if isinstance(document, Pairs):  # a key given twice: no mutation finds inside it
            break
        document, what = draw(_mutation(document))
        done.append(what)
    return document, done


# ---- bytes -------------------------------------------------------------------------------------
BAD_BYTES = (b"\xff", b"\xfe", b"\xc0\x80", b"\xc3\x28", b"\xed\xa0\x80", b"\xf8\x88\x80\x80",
             b"\x80", b"\x00", b"\xef\xbb\xbf", b"\r", b"\x1a")
"""Bytes no UTF-8 decoder takes (an overlong NUL, a surrogate, a lone continuation byte), a
NUL, a byte-order mark, CR and a DOS end-of-file."""


@st.composite
def _damaged(draw: st.DrawFn, text: bytes) -> tuple[bytes, str]:
    """@p text truncated, with bad bytes inserted, or re-encoded."""
    how = draw(st.sampled_from(("truncate", "insert", "bom", "utf-16", "garbage")))
    at = draw(st.integers(0, len(text)))
    if how == "truncate":
        return text[:at], f"truncated at {at}"
    if how == "insert":
        bad = draw(st.sampled_from(BAD_BYTES))
        return text[:at] + bad + text[at:], f"{bad!r} at {at}"
    if how == "bom":
        return b"\xef\xbb\xbf" + text, "BOM"
    if how == "utf-16":
        return text.decode("utf-8", "replace").encode("utf-16"), "UTF-16"
    return text + draw(st.binary(min_size=1, max_size=20)), "garbage appended"


# ---- the strategies ----------------------------------------------------------------------------
DEEP = (2, 100, 990, 1000, 1100, 5000, 100_000)


@st.composite
def random_documents(draw: st.DrawFn, reader: str, longest: int = LONGEST) -> Document:
    """Random JSON (any type at the top level), text that is not JSON, deep nesting, arrays
    of up to @p longest items, random bytes."""
    kind = draw(st.sampled_from(("json", "json", "json", "deep", "long", "text", "bytes")))
    if kind == "deep":
        depth = draw(st.sampled_from(DEEP))
        opening, closing = draw(st.sampled_from((("[", "]"), ('{"name": ', "}"),
                                                 ('{"waypoints": [', "]}"))))
        return Document(reader, (opening * depth + "1" + closing * depth).encode(),
                        origin=f"nested {depth} deep")
    if kind == "long":
        count = draw(st.sampled_from(sorted({min(n, longest) for n in (10_000, 100_000,
                                                                        1_000_000)})))
        item = draw(st.sampled_from(("0", '{"x": 0, "y": 0, "t": 0}', '"los"', "[]")))
        key = draw(st.sampled_from(("waypoints", "missions", "bounds", "name")))
        return Document(reader, f'{{"{key}": [{", ".join([item] * count)}]}}'.encode(),
                        origin=f"{key}: {count} x {item}")
    if kind == "text":
        return Document(reader, encode(draw(st.text(max_size=200))), origin="text")
    if kind == "bytes":
        return Document(reader, draw(st.binary(max_size=200)), origin="bytes")
    value = draw(values)
    text = encode(dump(value, draw(st.booleans())))
    if draw(st.integers(0, 9)) == 0:
        text, how = draw(_damaged(text))
        return Document(reader, text, origin=f"random JSON, {how}")
    return Document(reader, text, origin="random JSON")


@st.composite
def _sibling(draw: st.DrawFn, reader: str) -> tuple[str, bytes]:
    """A vehicle (or mission) file next to the document: valid or mutated."""
    name, document = draw(st.sampled_from(seeds()[reader]))
    if draw(st.booleans()):
        document, _ = _mutated(draw, document, 2)
    return name, encode(dump(document))


@st.composite
def mutated_documents(draw: st.DrawFn, reader: str, at_most: int = 4) -> Document:
    """A valid example of @p reader with 1 to @p at_most mutations (sometimes naming a file
    next to it, itself valid or mutated), serialised, sometimes damaged as bytes."""
    name, document = draw(st.sampled_from(seeds()[reader]))
    document = copy.deepcopy(document)
    siblings: list[tuple[str, bytes]] = []
    if reader == "mission" and draw(st.integers(0, 4)) == 0:
        where = draw(st.sampled_from((("model",), ("plant", "model"))))
        document.setdefault("plant", {}) if where[0] == "plant" else None
        if isinstance(_get(document, where[:-1]), dict):
            _set(document, where, draw(st.sampled_from((VEHICLE_SIBLING,
                                                         "./" + VEHICLE_SIBLING))))
            _, text = draw(_sibling("vehicle"))
            siblings.append((VEHICLE_SIBLING, text))
    if reader == "campaign" and draw(st.integers(0, 4)) == 0:
        document["missions"] = [MISSION_SIBLING]
        _, text = draw(_sibling("mission"))
        siblings.append((MISSION_SIBLING, text))
    document, done = _mutated(draw, document, at_most)
    text = encode(dump(document, draw(st.booleans())))
    origin = f"{name}: {'; '.join(done)}"
    if draw(st.integers(0, 19)) == 0:
        text, how = draw(_damaged(text))
        origin += f"; {how}"
    return Document(reader, text, tuple(siblings), origin)


def documents(reader: str, longest: int = LONGEST) -> st.SearchStrategy[Document]:
    """Mutated valid examples (three in four: one of them with a single mutation, which the
    reader often accepts, so that the checks behind the first refusal run too) and random
    documents for @p reader (arrays of up to @p longest items)."""
    return st.one_of(mutated_documents(reader, at_most=1), mutated_documents(reader),
                     mutated_documents(reader), random_documents(reader, longest))


# ---- the readers -------------------------------------------------------------------------------
def read_mission(path: Path, real: str) -> None:
    """What the mission command does before it flies: the file read and checked, the run
    prepared (the library's validators, the pre-flight check) with the file's law and preset."""
    mission = load_mission(path, library_limits(load(real)))
    law = mission.controller.get("guidance", "los")
    preset = mission.controller.get("preset", "default")
    runner.prepare(mission, law, preset, real)


def read_campaign(path: Path, real: str) -> None:
    """What the campaign command does before it flies (its first draws)."""
    del real  # a campaign names its own real types
    campaign = campaign_file.load_campaign(path, check_runs=False)
    campaign = dataclasses.replace(campaign, draws=min(campaign.draws, CAMPAIGN_DRAWS_CHECKED))
    campaign_file.check_draws(campaign)


def read_vehicle(path: Path, real: str) -> None:
    """What model-demo does before it measures: the parameter file read and built."""
    params.read_vehicle(load(real), path)


READER_FUNCTIONS: dict[str, Callable[[Path, str], None]] = {
    "mission": read_mission, "campaign": read_campaign, "vehicle": read_vehicle}
REFUSALS: dict[str, type[Exception]] = {
    "mission": MissionError, "campaign": campaign_file.CampaignError,
    "vehicle": params.ParameterError}
"""The one exception each reader refuses a document with."""


@dataclass(frozen=True)
class Outcome:
    """What a reader answered: "accepted", "refused" (``message`` is the refusal) or
    "finding" (``message`` says what went wrong)."""

    reader: str
    verdict: str
    message: str
    seconds: float


def message_problem(error: Exception, file: str) -> str:
    """What is wrong with a refusal's message ("" when it is one line ``FILE: FIELD: RULE``
    naming @p file)."""
    text = str(error)
    parts = [getattr(error, name, None) for name in ("file", "field", "rule")]
    if not all(isinstance(part, str) and part for part in parts):
        return f"no file, field and rule: {text!r}"
    if text != f"{parts[0]}: {parts[1]}: {parts[2]}":
        return f"not FILE: FIELD: RULE: {text!r}"
    if len(f"error: {text}".splitlines()) != 1:
        return f"not one line: {text[:300]!r}"
    if parts[0] != file:
        return f"names {parts[0]!r}, not the file read ({file!r})"
    return ""


def _where(error: BaseException) -> str:
    frames = traceback.extract_tb(error.__traceback__)
    return f" at {Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else ""


def write(document: Document, folder: Path) -> Path:
    """Writes @p document's files into @p folder (the previous document's siblings removed);
    the path of its main file."""
    for name in (VEHICLE_SIBLING, MISSION_SIBLING):
        (folder / name).unlink(missing_ok=True)
    for name, text in document.siblings:
        (folder / name).write_bytes(text)
    path = folder / MAIN_FILE[document.reader]
    path.write_bytes(document.text)
    return path


def judge(document: Document, real: str, folder: Path) -> Outcome:
    """Gives @p document to its reader (files in @p folder) and classifies the answer: any
    exception but the reader's refusal, a refusal whose message is not one FILE: FIELD: RULE
    line, and any warning (a line on stderr) are findings."""
    path = write(document, folder)
    start = time.perf_counter()
    verdict, message = "accepted", ""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            READER_FUNCTIONS[document.reader](path, real)
        except REFUSALS[document.reader] as error:
            problem = message_problem(error, str(path))
            verdict, message = ("finding", problem) if problem else ("refused", str(error))
        except RecursionError as error:  # before Exception: the deepest frames are useless
            verdict, message = "finding", f"RecursionError: {str(error)[:200]}"
        except Exception as error:  # noqa: BLE001 - any other exception is the finding
            verdict = "finding"
            message = f"{type(error).__name__}: {str(error)[:300]}{_where(error)}"
    seconds = time.perf_counter() - start
    if verdict != "finding" and caught:
        verdict = "finding"
        message = f"warning: {caught[0].category.__name__}: {caught[0].message}"
    return Outcome(document.reader, verdict, message, seconds)


def replay(text: Union[str, bytes], reader: str, folder: Path, real: str = "double",
           siblings: Sequence[tuple[str, bytes]] = ()) -> Outcome:
    """:func:`judge` of one document given as text (a regression test's minimal document)."""
    data = text.encode("utf-8", "surrogatepass") if isinstance(text, str) else text
    return judge(Document(reader, data, tuple(siblings)), real, folder)
