"""Fixtures of the pytest suites: the library of each real type under test and its model.

``AUVMPC_TEST_REALS`` (comma-separated, default "double,float") chooses the real types; ctest
runs each file once per type, a plain ``pytest`` runs both in one process. Hypothesis keeps no
example database (nothing is written into the checkout) and has no deadline: a float and a
double run differ in speed, and the property tests measure behaviour, not time.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import settings

from pyharness import Model, Native, load

settings.register_profile("auvmpc", database=None, deadline=None, print_blob=True)
settings.load_profile("auvmpc")

REALS = [r.strip() for r in os.environ.get("AUVMPC_TEST_REALS", "double,float").split(",")
         if r.strip()]


@pytest.fixture(scope="session", params=REALS)
def lib(request: pytest.FixtureRequest) -> Native:
    """The loaded library of one real type (session scope: loading is done once)."""
    return load(request.param)


@pytest.fixture(scope="session")
def model(lib: Native) -> Model:
    """The shipped vehicle (data/c_auv4_surrogate.json) on that library."""
    return Model(lib)


@pytest.fixture(scope="session")
def cross_flow_model(lib: Native) -> Model:
    """The shipped vehicle with the cross-flow drag of pyharness.testing.CROSS_FLOW."""
    from pyharness.params import read_document
    from pyharness.testing import CROSS_FLOW
    return Model(lib, {**read_document(), **CROSS_FLOW})


@pytest.fixture(scope="session")
def lift_model(lib: Native) -> Model:
    """The shipped vehicle with the cross-flow drag and the speed-proportional lift of
    pyharness.testing.CROSS_FLOW and LIFT."""
    from pyharness.params import read_document
    from pyharness.testing import CROSS_FLOW, LIFT
    return Model(lib, {**read_document(), **CROSS_FLOW, **LIFT})


# ---- recording every document the checkers see (tests/python/test_schemas.py) -----------------
# With AUVMPC_SCHEMA_RECORD=FILE, every mission document the mission checker judges and every
# campaign document parse_campaign judges is appended to FILE as one JSON line with the verdict
# ({"kind", "document", "ok", "field", "rule", "base_dir"}), so that the schemas can be compared
# with the harness on all the valid and invalid examples the test suites hold.
def _record_documents(path: str) -> None:
    import functools
    import json as json_module

    from pyharness import campaign_file, mission

    def write(kind: str, document: object, ok: bool, error: object, base_dir: object) -> None:
        try:
            text = json_module.dumps(document)  # NaN/Infinity survive as Python's extension
        except (TypeError, ValueError):
            return
        line = {"kind": kind, "document": text, "ok": ok,
                "field": getattr(error, "field", None), "rule": getattr(error, "rule", None),
                "base_dir": str(base_dir) if base_dir is not None else None}
        with open(path, "a", encoding="utf-8") as stream:
            stream.write(json_module.dumps(line) + "\n")

    checker_mission = mission._Checker.mission

    @functools.wraps(checker_mission)
    def recorded_mission(self: mission._Checker, document: object) -> mission.Mission:
        try:
            result = checker_mission(self, document)
        except mission.MissionError as error:
            write("mission", document, False, error, self.base_dir)
            raise
        write("mission", document, True, None, self.base_dir)
        return result

    mission._Checker.mission = recorded_mission  # type: ignore[method-assign]

    parse_campaign = campaign_file.parse_campaign

    @functools.wraps(parse_campaign)
    def recorded_campaign(document: object, file: str, campaign_dir: object) -> object:
        try:
            result = parse_campaign(document, file, campaign_dir)  # type: ignore[arg-type]
        except campaign_file.CampaignError as error:
            write("campaign", document, False, error, campaign_dir)
            raise
        write("campaign", document, True, None, campaign_dir)
        return result

    campaign_file.parse_campaign = recorded_campaign  # type: ignore[assignment]


if os.environ.get("AUVMPC_SCHEMA_RECORD"):
    _record_documents(os.environ["AUVMPC_SCHEMA_RECORD"])
