"""No traceback for any file (issue 25, item 3): the mission, campaign and vehicle readers answer
every document by accepting it or by refusing it with their own error, one line
"FILE: FIELD: RULE", within a time limit; never another exception, a warning or a hang.

The documents are pyharness.reader_fuzz's: random JSON and mutations of every valid example the
project ships (tools/fuzz_readers.py runs the same for 100,000+ documents, docs/ROBUSTNESS.md).
The readers are called directly; a few mutated documents also go through the command line in
this process (the accepted ones flown), for its exit status and its stderr. Then one test per
finding of the fuzz, with the smallest document that showed it.

AUVMPC_FUZZ_EXAMPLES (default 300) is the number of documents per reader for the readers,
AUVMPC_FUZZ_FLIGHTS (default 2) the accepted documents per reader flown by the command line.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Optional

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyharness import Native, paths, reader_fuzz, runner
from pyharness.__main__ import main
from pyharness.mission import library_limits, load_mission
from pyharness.native import load
from pyharness.reader_fuzz import Document, Outcome, dump, seeds

EXAMPLES = int(os.environ.get("AUVMPC_FUZZ_EXAMPLES", "300"))
FLIGHTS = int(os.environ.get("AUVMPC_FUZZ_FLIGHTS", "2"))
COMMANDS = 20 + 5 * FLIGHTS
"""Documents per reader given to the command line (one mutation each: often accepted)."""
TIME_LIMIT_S = 20.0
"""A document that takes longer is a hang (the longest here, 2.6 MB, take about 0.5 s)."""
LONGEST = 100_000
"""Items of the longest array here (2.6 MB, 0.5 s; the tool's reach 26 MB, a few s)."""
STEPS_FLOWN_MAX = 30_000
"""Accepted missions flown by the command line: at most Table 2's length (26,000 steps)."""

SUPPRESSED = [HealthCheck.too_slow, HealthCheck.data_too_large,
              HealthCheck.function_scoped_fixture]


class Hang(Exception):
    """The watchdog's alarm: a document took longer than TIME_LIMIT_S."""


@contextlib.contextmanager
def watchdog(seconds: float) -> Iterator[None]:
    """Raises Hang in the main thread after @p seconds (SIGALRM, POSIX): the reader is
    interrupted where it loops, and judge() reports the Hang as a finding."""
    def alarm(signum: int, frame: Any) -> None:
        raise Hang(f"no answer within {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("reader_fuzz")


def judged(document: Document, lib: Native, folder: Path) -> Outcome:
    """The reader's outcome of @p document, which must not be a finding."""
    with watchdog(TIME_LIMIT_S):
        outcome = reader_fuzz.judge(document, lib.real, folder)
    assert outcome.verdict != "finding", f"{outcome.message}\n  document: {document.origin}"
    return outcome


# ---- the examples and the fuzz -----------------------------------------------------------------
@pytest.mark.parametrize("reader", reader_fuzz.READERS)
def test_every_shipped_example_is_accepted(reader: str, lib: Native, folder: Path) -> None:
    """The mutations start from valid documents (the documentation's examples among them)."""
    assert len(seeds()[reader]) >= 2
    for name, document in seeds()[reader]:
        outcome = judged(Document(reader, dump(document).encode()), lib, folder)
        assert outcome.verdict == "accepted", f"{name}: {outcome.message}"


@pytest.mark.parametrize("reader", reader_fuzz.READERS)
@settings(max_examples=EXAMPLES, suppress_health_check=SUPPRESSED)
@given(data=st.data())
def test_a_reader_answers_every_document(reader: str, data: st.DataObject, lib: Native,
                                         folder: Path) -> None:
    document = data.draw(reader_fuzz.documents(reader, LONGEST), label="document")
    judged(document, lib, folder)


# ---- through the command line ------------------------------------------------------------------
def command(argv: list[str]) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of the harness's main() in this process, its streams
    encoded as a terminal's: stdout strict UTF-8, stderr with backslash escapes (Python's)."""
    out = io.TextIOWrapper(io.BytesIO(), encoding="utf-8")
    err = io.TextIOWrapper(io.BytesIO(), encoding="utf-8", errors="backslashreplace")
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    texts = []
    for stream in (out, err):
        stream.flush()
        texts.append(stream.buffer.getvalue().decode("utf-8"))  # type: ignore[attr-defined]
    return status, texts[0], texts[1]


def refused_by_the_command(argv: list[str], message: str) -> None:
    status, _, err = command(argv)
    assert (status, err) == (2, f"error: {message}\n"), err


def flown_by_the_command(argv: list[str]) -> None:
    status, _, err = command(argv)
    assert status in (0, 1) and "Traceback" not in err, err


def mission_steps(path: Path, real: str) -> int:
    mission = load_mission(path, library_limits(load(real)))
    return runner.prepare(mission, mission.controller.get("guidance", "los"),
                          mission.controller.get("preset", "default"), real).steps


def campaign_runs(path: Path) -> int:
    document = json.loads(path.read_text())
    return len(document["missions"]) * len(document.get("guidance", ["los"])) * len(
        document.get("preset", ["default"])) * len(document.get("real", ["double"]))


def argv_of(reader: str, path: Path, real: str, out: Path) -> Optional[list[str]]:
    """The command line that flies an accepted document, None when it would fly too long."""
    if reader == "mission":
        if mission_steps(path, real) > STEPS_FLOWN_MAX:
            return None
        return ["mission", str(path), "--real", real, "--json", str(out / "r.json"),
                "--csv", str(out / "s.csv")]
    if reader == "campaign":
        if campaign_runs(path) > 2:
            return None
        return ["campaign", str(path), "--draws", "1", "--workers", "1", "--no-plots",
                "--out", str(out)]
    return ["model-demo", "--params", str(path), "--real", real]


@pytest.mark.parametrize("reader", reader_fuzz.READERS)
@settings(max_examples=COMMANDS, suppress_health_check=SUPPRESSED)
@given(data=st.data())
def test_the_command_line_answers_with_its_status_and_one_line(
        reader: str, data: st.DataObject, lib: Native, folder: Path,
        tmp_path_factory: pytest.TempPathFactory) -> None:
    """A refused document: exit 2 and its one line on stderr; an accepted one (the first
    FLIGHTS short enough): flown, exit 0 or 1, no traceback."""
    document = data.draw(reader_fuzz.mutated_documents(reader, at_most=1), label="document")
    outcome = judged(document, lib, folder)
    path = folder / reader_fuzz.MAIN_FILE[reader]
    if outcome.verdict == "refused":
        real = ["--real", lib.real] if reader != "campaign" else []
        argv = [reader if reader != "vehicle" else "model-demo"]
        argv += [str(path)] if reader != "vehicle" else ["--params", str(path)]
        refused_by_the_command(argv + real, outcome.message)
        return
    flown = _FLOWN.setdefault((reader, lib.real), [])
    if len(flown) < FLIGHTS:
        argv = argv_of(reader, path, lib.real, tmp_path_factory.mktemp("flight"))
        if argv is not None:
            flown_by_the_command(argv)
            flown.append(document.origin)


_FLOWN: dict[tuple[str, str], list[str]] = {}
"""The accepted documents flown so far, per reader and real type."""


# ---- the findings, each with its smallest document ---------------------------------------------
TWO = [{"x": 0, "y": 0, "t": 0}, {"x": 100, "y": 0, "t": 100}]
CAMPAIGN = {"name": "c", "missions": ["c_auv4_table2"], "draws": 1, "seed": 0}


def vehicle(**changes: Any) -> dict[str, Any]:
    """The shipped vehicle with @p changes."""
    document = json.loads((paths.data_dir() / "c_auv4_surrogate.json").read_text())
    return {**document, **changes}


def nested(depth: int) -> str:
    return "[" * depth + "]" * depth


# (name, reader, document text, a file next to it, field and words of the rule, or None for a
# document to accept); the comment says what the reader did before
FINDINGS: list[tuple[str, str, str, Optional[tuple[str, str]], Optional[str], str]] = [
    # OverflowError: int too large to convert to float
    ("integer beyond a double", "mission",
     dump({"name": "m", "waypoints": TWO, "duration": 10 ** 400}), None,
     "duration", "must be a finite number, not an integer of 401 digits"),
    # ValueError from json: Exceeds the limit (4300 digits) for integer string conversion
    ("integer of 5000 digits", "mission",
     '{"name": "m", "waypoints": ' + dump(TWO) + ', "duration": ' + "9" * 5000 + "}", None,
     "duration", "must be a finite number, not an integer of 5000 digits"),
    # ValueError: math domain error (the pre-flight position grid of a subnormal radius)
    ("subnormal acceptance radius", "mission",
     dump({"name": "m", "acceptance_radius": 5e-324, "waypoints": TWO}), None,
     "waypoints[1].x", "resolves 100 m only to"),
    # OverflowError: math range error (the pre-flight grid of a radius near the largest double)
    ("acceptance radius near the largest double", "mission",
     dump({"name": "m", "acceptance_radius": 1e300,
           "waypoints": [{"x": 0, "y": 0, "t": 0}, {"x": 1.7e308, "y": 0, "t": 1}]}), None,
     "waypoints[1].x", "the navigation filter's range"),
    # ValueError: embedded null byte (the model looked up as a path)
    ("model name with a NUL", "mission",
     dump({"name": "m", "waypoints": TWO, "model": "a\x00b"}), None, "model", "unknown model"),
    # RuntimeError: Could not determine home directory
    ("model path of an unknown user's home", "mission",
     dump({"name": "m", "waypoints": TWO, "model": "~nosuchuser/v.json"}), None, "model",
     "unknown model"),
    # OSError: [Errno 36] File name too long
    ("model name too long for a file", "mission",
     dump({"name": "m", "waypoints": TWO, "model": "a" * 5000}), None, "model", "unknown model"),
    # UnicodeEncodeError: surrogates not allowed (the model looked up as a path)
    ("model name with a lone surrogate", "mission",
     dump({"name": "m", "waypoints": TWO, "model": "\ud800"}), None, "model",
     "not valid Unicode: a lone surrogate"),
    # accepted, then the report's print raised UnicodeEncodeError (exit 1, a traceback)
    ("mission name with a lone surrogate", "mission",
     dump({"name": "\ud800", "waypoints": TWO}), None, "name",
     "not valid Unicode: a lone surrogate"),
    # "FILE: a<newline>b: unknown field": two lines
    ("key with a line break", "mission", dump({"a\nb": 1}), None, '"a\\nb"', "unknown field"),
    # "FILE: : unknown field": no FIELD
    ("empty key", "mission", dump({"": 1}), None, '""', "unknown field"),
    # OverflowError in the pre-flight check (the inline vehicle's model built)
    ("inline vehicle with an integer beyond a double", "mission",
     dump({"name": "m", "waypoints": TWO, "model": vehicle(m=10 ** 400)}), None, "model.m",
     "must be a finite number, not an integer of 401 digits"),
    # OverflowError when the run was prepared (the plant's model built)
    ("plant vehicle with an integer beyond a double", "mission",
     dump({"name": "m", "waypoints": TWO, "plant": {"model": vehicle(m=10 ** 400)}}), None,
     "plant.model.m", "must be a finite number, not an integer of 401 digits"),
    # RecursionError (the named vehicle file read to see whether it is one)
    ("vehicle file nested 5000 deep", "mission",
     dump({"name": "m", "waypoints": TWO, "model": "vehicle.json"}),
     ("vehicle.json", nested(5000)), "model", "unknown model"),
    # minutes and gigabytes before the first rule (a mutation of Table 2, 645 MB: a hang)
    ("mission larger than 16 MiB", "mission",
     '{"name": "m", "waypoints": [' + '{"x": 0, "y": 0, "t": 0}, ' * 700_000 + "0]}", None,
     "(file)", "larger than 16 MiB"),
    # RecursionError from json
    ("campaign nested 100000 deep", "campaign", nested(100_000), None, "(top level)",
     "nested more than 64 levels deep"),
    # RecursionError in copy.deepcopy of base (json had read it)
    ("campaign base nested 500 deep", "campaign",
     dump(CAMPAIGN)[:-1] + ', "base": {"plant": {"model": ' + nested(500) + "}}}", None,
     "base.plant.model" + "[0]" * 61, "nested more than 64 levels deep"),
    # accepted, with the first name dropped silently
    ("campaign key given twice", "campaign",
     '{"name": "a", "name": "b", "missions": ["c_auv4_table2"], "draws": 1, "seed": 0}', None,
     "name", "field given twice"),
    # OverflowError: int too large to convert to float
    ("campaign uniform bound beyond a double", "campaign",
     dump({**CAMPAIGN, "vary": {"current.speed": {"uniform": [0, 10 ** 400]}}}), None,
     "vary.current.speed.uniform[1]", "must be a finite number, not an integer of 401"),
    # OverflowError from numpy: high - low range exceeds valid bounds
    ("campaign uniform range beyond a double", "campaign",
     dump({**CAMPAIGN, "vary": {"current.speed": {"uniform": [-1e308, 1e308]}}}), None,
     "vary.current.speed.uniform", "hi - lo must be a finite number"),
    # ValueError from numpy's draw: high - low < 0 (-0.0 - 0.0 has its sign bit)
    ("campaign uniform range from 0 to -0", "campaign",
     dump({**CAMPAIGN, "vary": {"current.speed": {"uniform": [0.0, -0.0]}}}), None, None, ""),
    # accepted; its run raised MissionError in the flight (exit 1, a traceback)
    ("campaign whose run the library refuses", "campaign",
     dump({**CAMPAIGN, "base": {"initial_state": {"u": 3.9}}}), None, "base.initial_state.u",
     "|u| must be at most"),
    # accepted; its output folder out/<name> raised ValueError: embedded null byte
    ("campaign name with a NUL", "campaign", dump({**CAMPAIGN, "name": "a\x00"}), None, "name",
     "must be a folder name"),
    # accepted; its output folder out/../x was outside out/
    ("campaign name out of its folder", "campaign", dump({**CAMPAIGN, "name": "../x"}), None,
     "name", "must be a folder name"),
    # "FILE: <U+0085>: unknown field": a line separator in the message
    ("campaign key with a line separator", "campaign", dump({**CAMPAIGN, "\x85": 1}), None,
     '"\\x85"', "unknown field"),
    # RecursionError (the mission file it names)
    ("campaign's mission nested 5000 deep", "campaign",
     dump({**CAMPAIGN, "missions": ["mission.json"]}), ("mission.json", nested(5000)),
     "missions[0]", "nested more than 64 levels deep"),
    # TypeError: expected str, bytes or os.PathLike object, not int (plant.scale.*'s names)
    ("campaign scaling every coefficient of a plant model 5", "campaign",
     dump({**CAMPAIGN, "base": {"plant": {"model": 5}},
           "vary": {"plant.scale.*": {"uniform": [0.9, 1.1]}}}), None, "base.plant.model",
     "must be a string, not a number"),
    # ParameterError "no parameter file '...'" (no campaign file, no field)
    ("campaign scaling every coefficient of an unknown plant model", "campaign",
     dump({**CAMPAIGN, "base": {"plant": {"model": "nope"}},
           "vary": {"plant.scale.*": {"uniform": [0.9, 1.1]}}}), None, "base.plant.model",
     "unknown model 'nope'"),
    # "FILE is not valid JSON: ..." (not FILE: FIELD: RULE)
    ("vehicle not JSON", "vehicle", "{", None, "line 1 column 2", "not valid JSON"),
    # RecursionError from json
    ("vehicle nested 5000 deep", "vehicle", nested(5000), None, "(top level)",
     "nested more than 64 levels deep"),
    # UnicodeDecodeError
    ("vehicle not UTF-8", "vehicle", "\udcff", None, "(file)", "can't decode byte 0xff"),
    # OverflowError: int too large to convert to float
    ("vehicle integer beyond a double", "vehicle", dump(vehicle(m=10 ** 400)), None, "m",
     "must be a finite number, not an integer of 401 digits"),
    # ValidationError (model-demo: a traceback, exit 1)
    ("vehicle the library refuses", "vehicle", dump(vehicle(m=-1)), None, "m",
     "must be > 0 (got -1) (model.m of the"),
    # "parameters: missing ['D_quad']; expected [...]" (no file)
    ("vehicle without a coefficient", "vehicle",
     dump({k: v for k, v in vehicle().items() if k != "D_quad"}), None, "D_quad",
     "missing required field"),
    # accepted, with the base's sensors replaced silently by the drawn seed's object
    ("campaign base of sensors no object", "campaign",
     dump({**CAMPAIGN, "base": {"sensors": [5]}}), None, "base.sensors",
     "must be an object, not an array"),
    # "FILE must hold a JSON object" (no field)
    ("vehicle an array", "vehicle", "[]", None, "(top level)", "must be a JSON object"),
    # "m must be a number, not '545'" (no file)
    ("vehicle number as a string", "vehicle", dump(vehicle(m="545")), None, "m",
     "must be a number, not a string ('545')"),
]


@pytest.mark.parametrize("name, reader, text, sibling, field, words", FINDINGS,
                         ids=[finding[0] for finding in FINDINGS])
def test_each_finding_is_now_answered(
        name: str, reader: str, text: str, sibling: Optional[tuple[str, str]],
        field: Optional[str], words: str, lib: Native, tmp_path: Path) -> None:
    siblings = [(sibling[0], sibling[1].encode())] if sibling else []
    outcome = reader_fuzz.replay(text.encode("utf-8", "surrogateescape"), reader, tmp_path,
                                 lib.real, siblings)
    path = tmp_path / reader_fuzz.MAIN_FILE[reader]
    if field is None:  # a valid document a reader failed on
        assert outcome.verdict == "accepted", outcome.message
        return
    assert outcome.verdict == "refused", outcome.message
    assert outcome.message.startswith(f"{path}: {field}: "), outcome.message
    assert words in outcome.message, outcome.message


def test_a_vehicle_the_library_refuses_exits_2_from_model_demo(lib: Native,
                                                              tmp_path: Path) -> None:
    """It was a ValidationError's traceback, exit 1."""
    path = tmp_path / "v.json"
    path.write_text(dump(vehicle(m=-1)))
    refused_by_the_command(["model-demo", "--params", str(path), "--real", lib.real],
                           f"{path}: m: must be > 0 (got -1) (model.m of the {lib.real} library)")


@pytest.mark.parametrize("changes, status, words", [
    # AuvmpcError: auvmpc_model_plant_rk4_step returned non_finite, a traceback
    ({"rho": 1e16}, 1, "cannot be measured in"),
    # ValueError: the surge speed did not rise through its target in 40 s, a traceback; the
    # run now lasts ten of the vehicle's surge time constants (here 60 s): measured
    ({"D_quad": 1e-320}, 0, ""),
    # a hang: the turning circle's lap of 1.1e6 s, 22 million steps of 0.05 s
    ({"C_L": 1e-6}, 0, ""),
])
def test_a_vehicle_the_demo_cannot_measure_ends_in_one_line(
        changes: dict[str, float], status: int, words: str, lib: Native,
        tmp_path: Path) -> None:
    path = tmp_path / "v.json"
    path.write_text(dump(vehicle(**changes)))
    with watchdog(TIME_LIMIT_S):
        got, _, err = command(["model-demo", "--params", str(path), "--real", lib.real])
    assert got == status and err.count("\n") == (1 if words else 0), err
    assert words in err and "Traceback" not in err, err


def test_a_campaign_whose_run_the_library_refuses_exits_2(lib: Native, tmp_path: Path) -> None:
    """It was checked, then its run raised MissionError: a traceback, exit 1."""
    path = tmp_path / "c.json"
    path.write_text(dump({**CAMPAIGN, "base": {"initial_state": {"u": 3.9}}}))
    status, _, err = command(["campaign", str(path), "--workers", "1", "--no-plots",
                              "--out", str(tmp_path / "out")])
    assert status == 2 and err.startswith(f"error: {path}: base.initial_state.u: ") \
        and err.count("\n") == 1, err


def test_a_mission_name_no_terminal_prints_exits_2(lib: Native, tmp_path: Path) -> None:
    """It was accepted, and printing the report raised UnicodeEncodeError: a traceback."""
    path = tmp_path / "m.json"
    path.write_text(dump({"name": "\ud800", "waypoints": TWO}))
    refused_by_the_command(["mission", str(path), "--real", lib.real],
                           f"{path}: name: not valid Unicode: a lone surrogate (\\ud800-\\udfff)"
                           " in the string")

