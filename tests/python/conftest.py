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
