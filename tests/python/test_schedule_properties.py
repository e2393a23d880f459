"""Property tests of the arrival-time scheduler (include/auvmpc/schedule.h): monotone plans,
bounded and flagged over the whole domain, the documented accuracy of its simulation against
an independent one, and bad input refused with nothing written.

Tolerances derive from the machine epsilon ``eps`` of the library's real type, as in
test_guidance_properties.py; every Python reference is computed in float64.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from pyharness import Model, Native
from pyharness import guidance as gd
from pyharness.model import NX
from pyharness.testing import bad_values, filled, real, snapshot

# Example counts: each plan is cheap, the reference simulation of the accuracy test is not.
EXAMPLES_SCHEDULE = 200
EXAMPLES_SCHEDULE_REFERENCE = 100
EXAMPLES_BAD = 120


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


presets = st.sampled_from(sorted(gd.PRESETS))


# ---- the scheduler ------------------------------------------------------------------------------

def surge_params(model: Model) -> dict[str, float]:
    p = model.ptr.p
    return {"mass": float(model.ptr.M[0]), "X_u": float(p.X_u), "D_quad": float(p.D_quad),
            "F_max": float(p.F_T_max), "F_min": float(p.F_T_min)}


def resistance(p: dict[str, float], u: float) -> float:
    return -p["X_u"] * u + p["D_quad"] * math.tanh(10.0 * u) * u * u


def steady(p: dict[str, float], thrust: float) -> float:
    """float64 steady speed of the straight-ahead model for thrust >= 0 (bisection)."""
    lo, hi = 0.0, 8.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if resistance(p, mid) < thrust else (lo, mid)
    return 0.5 * (lo + hi)


def reference_distance(p: dict[str, float], thrust: float, u0: float, current: float,
                       time_left: float) -> float:
    """float64 ground distance in @p time_left at constant @p thrust: RK4 at 0.05 s (h / tau
    <= 0.01, global error ~1e-8 relative) for up to 200 s, then the steady speed. The slowest
    surge time constant over the speeds reached is below 7 s, so after 200 s (> 28 tau) the
    speed is steady to ~1e-12 m/s and the extrapolation is exact to far below a millimetre."""
    h, span = 0.05, min(time_left, 200.0)
    n = int(math.ceil(span / h))
    h = span / n
    u, s, inv = u0, 0.0, 1.0 / p["mass"]

    def acc(v: float) -> float:
        return (thrust - resistance(p, v)) * inv

    for _ in range(n):
        k1 = acc(u)
        k2 = acc(u + 0.5 * h * k1)
        k3 = acc(u + 0.5 * h * k2)
        k4 = acc(u + h * k3)
        s += h / 6.0 * (u + 2.0 * (u + 0.5 * h * k1) + 2.0 * (u + 0.5 * h * k2) + u + h * k3)
        u += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    s += span * current
    if time_left > span:
        s += (time_left - span) * (steady(p, thrust) + current)
    return s


def spread(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in [lo, hi] spread over the interval, mixed with hypothesis' own floats for the
    edge cases (those, like its integers, favour the ends and simple values: multiplying the
    integer by an odd constant modulo 2^20 scatters the favoured small ones evenly)."""
    even = st.integers(0, (1 << 20) - 1).map(
        lambda k: lo + (hi - lo) * ((k * 0x9E3779B1) % (1 << 20)) / float(1 << 20))
    return st.one_of(even, even, _floats(lo, hi))


@st.composite
def deadlines(draw: Any, longest: float) -> tuple[float, float]:
    """(distance, time_left): a third of the draws independent (mostly infeasible), the rest
    at a pace of 0..3.5 m/s, which crosses the feasible band (1.2..2.57 m/s from rest or
    cruise), its edges and both sides."""
    time_left = draw(st.one_of(spread(1.0, longest), _floats(-100.0, longest)))
    if draw(st.integers(0, 2)) == 0:
        return draw(_floats(-100.0, 2.6 * longest)), time_left
    return draw(spread(0.0, 3.5)) * max(abs(time_left), 1.0), time_left


@settings(max_examples=EXAMPLES_SCHEDULE)
@given(preset=presets, request=deadlines(3000.0),
       later=st.one_of(_floats(0.01, 1.0), _floats(1e-7, 1e-3)),
       surge=_floats(0.5, 2.6), current=_floats(-0.3, 0.5))
def test_later_deadline_never_asks_for_more_speed(model: Model, preset: str,
                                                  request: tuple[float, float], later: float,
                                                  surge: float, current: float) -> None:
    """u_d and F_Tn at time_left + delta are at most those at time_left, exactly (schedule_plan.c
    claims F_Tn monotone in the deadline: the bracket and iteration count are fixed).

    The domain keeps the ground speed positive (u starts >= 0.5 m/s and every thrust tried
    holds >= 1.2 m/s, c >= -0.3 m/s), so more time covers more ground at every thrust; delta
    runs from 1e-7 of the time left (rounding-sized: in float T + delta may equal T) to 100 %
    of it, so this also checks that the simulated distance does not fall with T by rounding
    where a comparison of the bisection could notice (none seen in 40 000 examples)."""
    distance, time_left = request
    delta = later * max(abs(time_left), 1.0)
    a = gd.schedule_compute(model, preset, distance, time_left, surge, current)
    b = gd.schedule_compute(model, preset, distance, time_left + delta, surge, current)
    assert b["thrust"] <= a["thrust"], (a, b)
    assert b["surge_speed"] <= a["surge_speed"], (a, b)


@settings(max_examples=EXAMPLES_SCHEDULE)
@given(preset=presets, request=deadlines(5000.0),
       more=st.one_of(_floats(0.0, 1000.0), _floats(0.0, 1e-3)), surge=_floats(-3.0, 3.0),
       current=_floats(-1.0, 1.0))
def test_more_distance_never_asks_for_less_speed(model: Model, preset: str,
                                                 request: tuple[float, float], more: float,
                                                 surge: float, current: float) -> None:
    """u_d and F_Tn are non-decreasing in the distance, for any increment (even one ulp): the
    simulations do not depend on the distance, which only enters the comparisons."""
    distance, time_left = request
    a = gd.schedule_compute(model, preset, distance, time_left, surge, current)
    b = gd.schedule_compute(model, preset, distance + more, time_left, surge, current)
    assert b["thrust"] >= a["thrust"], (a, b)
    assert b["surge_speed"] >= a["surge_speed"], (a, b)


def _full_thrust_speed(model: Model, preset: Any) -> float:
    """u_max as the scheduler clamps to it: a past-due plan runs at full thrust, so its u_d
    is clamp(steady(F_max), floor, u_max) = u_max exactly."""
    return gd.schedule_compute(model, preset, 1.0, -1.0, 0.0, 0.0)["surge_speed"]


@settings(max_examples=EXAMPLES_SCHEDULE)
@given(preset=presets, distance=st.one_of(_floats(-gd.SPAN_MAX, gd.SPAN_MAX),
                                          _floats(-10.0, 1e4)),
       time_left=st.one_of(_floats(-gd.SPAN_MAX, gd.SPAN_MAX), _floats(-10.0, 4e3)),
       surge=_floats(-gd.SPEED_MAX, gd.SPEED_MAX),
       current=_floats(-gd.SPEED_MAX, gd.SPEED_MAX), steps=st.integers(1, 64),
       iterations=st.integers(1, 48), floor=_floats(0.0, gd.SPEED_MAX),
       default_floor=st.booleans())
def test_plans_are_bounded_finite_and_flagged_over_the_whole_domain(
        model: Model, preset: str, distance: float, time_left: float, surge: float,
        current: float, steps: int, iterations: int, floor: float,
        default_floor: bool) -> None:
    """Anywhere in the accepted domain (and any step count, iteration count and floor): the
    call returns OK or SCHEDULE_INFEASIBLE, every output is finite, F_Tn lies within the
    thrust bounds, u_d within [min(floor, u_max), u_max], and the reason is consistent with
    the plan: past due iff time_left <= 0 (full thrust), too late (full thrust) only when
    full thrust covers less than the distance, too early (the floor thrust) only when the
    floor covers more."""
    lib = model.native
    overrides: dict[str, Any] = {"preset": preset, "rk4_steps": steps,
                                 "bisection_iterations": iterations}
    if not default_floor:
        overrides["min_surge_speed"] = floor
    plan = gd.schedule_compute(model, overrides, distance, time_left, surge, current)
    event(f"reason {plan['reason']}")
    p = surge_params(model)
    u_max = _full_thrust_speed(model, overrides)
    floor_real = gd.schedule_settings(lib, overrides).min_surge_speed
    assert plan["status"] == ("ok" if plan["feasible"] else "schedule_infeasible")
    assert plan["feasible"] == (plan["reason"] == "on_time")
    for key in ("thrust", "surge_speed", "covered"):
        assert math.isfinite(plan[key])
    assert p["F_min"] <= plan["thrust"] <= p["F_max"]
    assert min(floor_real, u_max) <= plan["surge_speed"] <= u_max
    assert 0 <= plan["simulations"] <= 3 + iterations
    d = real(lib, distance)
    if real(lib, time_left) <= 0.0:
        assert plan["reason"] == "past_due" and plan["thrust"] == p["F_max"]
    elif plan["reason"] == "too_late":
        assert plan["thrust"] == p["F_max"] and plan["covered"] < d
    elif plan["reason"] == "too_early":
        assert plan["covered"] > d
    else:
        assert plan["reason"] == "on_time"
    assert plan["reason"] != "past_due" or real(lib, time_left) <= 0.0


DOCUMENTED_SIMULATION_ERROR = 0.014
"""m: schedule_plan.c, STEP_PER_TAU: "3 mm with 32 steps from cruise, up to 14 mm from rest to full
thrust". (It used to claim 3 mm over any horizon; this test found 13-14 mm.)"""
SIMULATION_ERROR = 0.02
"""m: the largest error measured of the default 32-step simulation against a converged one,
14 mm (from rest at full thrust: 13.0 mm; from 2.6 m/s at the floor thrust: 13.9 mm; both
independent of the horizon once it exceeds ~100 s), with 40 % to spare. At 2.5 m/s it is
0.006 s of arrival time."""


def simulation_rounding(lib: Native, speed: float, time_left: float) -> float:
    """Bound on the rounding error of one straight-ahead simulation of the scheduler covering
    at most @p speed * @p time_left: the distance takes 32 increments, each rounded to eps / 2
    of the sum; the remainder adds one product; and the speed it extrapolates is good to ~2
    ulp (the RK4 map stalls within an ulp of its fixed point), which the remainder multiplies
    by <= T: (16 + 1 + 4) eps U T, rounded up to 32 eps U T (the measured float error is
    far smaller, ~0.3 mm at 1500 s)."""
    return 32.0 * lib.eps * speed * time_left


@pytest.mark.parametrize(("surge", "time_left", "distance"),
                         [(0.0, 200.0, 1e6), (2.6, 150.0, -1.0)])
def test_scheduler_simulation_meets_its_documented_accuracy(model: Model, surge: float,
                                                            time_left: float,
                                                            distance: float) -> None:
    """The distance a plan reports as covered (full thrust for a far target, the floor
    thrust for one already reached) against the float64 reference, within the documented
    14 mm plus rounding."""
    lib = model.native
    plan = gd.schedule_compute(model, "default", distance, time_left, surge, 0.0)
    assert plan["reason"] == ("too_late" if distance > 0 else "too_early")
    p = surge_params(model)
    ref = reference_distance(p, plan["thrust"], real(lib, surge), 0.0, time_left)
    rounding = simulation_rounding(lib, 2.6, time_left)
    assert abs(plan["covered"] - ref) <= DOCUMENTED_SIMULATION_ERROR + rounding


@settings(max_examples=EXAMPLES_SCHEDULE_REFERENCE)
@given(preset=presets, request=deadlines(1500.0), surge=_floats(0.0, 2.6),
       current=_floats(-0.3, 0.3))
def test_plan_reasons_match_an_independent_simulation(model: Model, preset: str,
                                                      request: tuple[float, float],
                                                      surge: float, current: float) -> None:
    """The reason agrees with a fine float64 simulation of the straight-ahead model at full
    thrust and at the floor thrust, away from the boundaries; an on-time plan's thrust covers
    the distance; u_max is the steady speed at full thrust."""
    lib = model.native
    p = surge_params(model)
    distance, time_left = real(lib, request[0]), real(lib, request[1])
    surge, current = real(lib, surge), real(lib, current)
    plan = gd.schedule_compute(model, preset, distance, time_left, surge, current)
    event(f"reason {plan['reason']}")
    floor = real(lib, gd.schedule_settings(lib, preset).min_surge_speed)
    u_max = _full_thrust_speed(model, preset)
    # u_max: C's resistance at the root is off by <= 4 eps F (3 products and a sum, tanh
    # <= 1 ulp), which moves the root by 4 eps F / slope, plus 2 ulp of the speed itself.
    slope_max = -p["X_u"] + p["D_quad"] * 2.0 * u_max  # resistance' at u_max (tanh = 1 there)
    assert abs(u_max - steady(p, p["F_max"])) <= (4.0 * lib.eps * p["F_max"] / slope_max +
                                                  2.0 * lib.eps * u_max)
    if time_left <= 0.0:
        assert plan["reason"] == "past_due"
        return
    f_lo = resistance(p, floor)
    # Discretisation: schedule_plan.c (STEP_PER_TAU) documents the 32-step RK4 at 3 mm of the plant
    # over any horizon, but it errs by up to 14 mm when the speed starts far from where the
    # thrust settles it (see test_scheduler_simulation_meets_its_documented_accuracy, xfail):
    # SIMULATION_ERROR bounds the measured error with 40 % to spare. Plus rounding (see
    # simulation_rounding).
    margin = SIMULATION_ERROR + simulation_rounding(lib, u_max + abs(current), time_left)
    full = reference_distance(p, p["F_max"], surge, current, time_left)
    slow = reference_distance(p, f_lo, surge, current, time_left)
    if full < distance - margin:
        assert plan["reason"] == "too_late", (plan, full, slow)
    elif slow > distance + margin:
        assert plan["reason"] == "too_early", (plan, full, slow)
    elif full > distance + margin and slow < distance - margin:
        assert plan["reason"] == "on_time", (plan, full, slow)
        # The thrust is bisected to (F_max - f_lo) 2^-iterations; the distance moves by at
        # most T / min resistance' = T / (-X_u) per newton.
        settle = (p["F_max"] - f_lo) * 2.0 ** -24 * time_left / -p["X_u"]
        covered = reference_distance(p, plan["thrust"], surge, current, time_left)
        assert abs(covered - distance) <= margin + settle, (plan, covered)
        assert abs(plan["covered"] - distance) <= margin + settle
        # u_d is the steady speed F_Tn holds (clamped to [floor, u_max]), good to the same
        # bound as u_max above.
        held = min(max(steady(p, plan["thrust"]), floor), u_max)
        assert abs(plan["surge_speed"] - held) <= (4.0 * lib.eps * p["F_max"] / -p["X_u"] +
                                                   2.0 * lib.eps * u_max)



# ---- bad input: the right status and nothing written ----------------------------------------

@settings(max_examples=EXAMPLES_BAD)
@given(data=st.data(), preset=presets, distance=_floats(-1000.0, 1000.0),
       time_left=_floats(-100.0, 1000.0), surge=_floats(0.0, 2.6))
def test_schedule_compute_refuses_bad_input(model: Model, data: st.DataObject, preset: str,
                                            distance: float, time_left: float,
                                            surge: float) -> None:
    """Non-finite request values are NON_FINITE, values beyond the span or speed limits
    OUT_OF_DOMAIN, broken settings INVALID_ARGUMENT / NON_FINITE / OUT_OF_DOMAIN, an
    uninitialised model NOT_INITIALIZED, NULL INVALID_ARGUMENT; the plan keeps its sentinel."""
    lib = model.native
    ffi = lib.ffi
    values = {"distance": distance, "time_left": time_left, "surge_speed": surge,
              "current_along": 0.0}
    settings_ = gd.schedule_settings(lib, preset)
    model_ptr = model.ptr
    case = data.draw(st.sampled_from(["non_finite", "span", "speed", "settings_int",
                                      "settings_real", "model", "null"]))
    expected = "invalid_argument"
    if case == "non_finite":
        values[data.draw(st.sampled_from(sorted(values)))] = data.draw(
            st.sampled_from(bad_values(lib)))
        expected = "non_finite"
    elif case == "span":  # |distance| or time_left beyond AUVMPC_SCHEDULE_SPAN_MAX
        key = data.draw(st.sampled_from(["distance", "time_left"]))
        sign = -1.0 if key == "distance" and data.draw(st.booleans()) else 1.0
        values[key] = sign * 2.0 * gd.SPAN_MAX
        expected = "out_of_domain"
    elif case == "speed":
        key = data.draw(st.sampled_from(["surge_speed", "current_along"]))
        values[key] = data.draw(st.sampled_from([-1.0, 1.0])) * 2.0 * gd.SPEED_MAX
        expected = "out_of_domain"
    elif case == "settings_int":
        field, value = data.draw(st.sampled_from([
            ("rk4_steps", 0), ("rk4_steps", 65), ("bisection_iterations", 0),
            ("bisection_iterations", 49), ("distance", 2), ("use_current", 2),
            ("replan_at_switch", -1)]))
        setattr(settings_, field, value)
    elif case == "settings_real":
        field, value, expected = data.draw(st.sampled_from([
            ("period", math.nan, "non_finite"), ("period", 0.0, "out_of_domain"),
            ("period", -20.0, "out_of_domain"), ("period", 2.0 * gd.SPAN_MAX, "out_of_domain"),
            ("min_surge_speed", math.inf, "non_finite"),
            ("min_surge_speed", -0.1, "out_of_domain"),
            ("min_surge_speed", 2.0 * gd.SPEED_MAX, "out_of_domain")]))
        setattr(settings_, field, value)
    elif case == "model":
        model_ptr = data.draw(st.sampled_from(["zeroed", "garbage"]))
        model_ptr = (ffi.new("auvmpc_model *") if model_ptr == "zeroed"
                     else filled(lib, "auvmpc_model"))
        expected = "not_initialized"
    plan = filled(lib, "auvmpc_schedule_plan")
    before = snapshot(lib, plan)
    with np.errstate(over="ignore"):
        request = gd.request_struct(lib, **values)
    if case == "null":
        args: list[Any] = [model_ptr, settings_, request, plan]
        args[data.draw(st.integers(0, 3))] = None
        status = gd.schedule_compute_raw(lib, *args)
    else:
        status = gd.schedule_compute_raw(lib, model_ptr, settings_, request, plan)
    assert lib.status_name(status) == expected
    assert snapshot(lib, plan) == before


def test_schedule_request_after_completion_writes_nothing(lib: Native) -> None:
    """A completed mission has no request: MISSION_COMPLETE and the request keeps its
    sentinel; an uninitialised manager is NOT_INITIALIZED."""
    wps = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 60.0]])
    manager = gd.WaypointManager(lib, wps, 10.0)
    state = [100.0, 0.0, 0.0, 1.5, 0.0, 0.0]
    assert manager.update(10.0, state).status == "mission_complete"
    for target, expected in ((manager.ptr, "mission_complete"),
                             (lib.ffi.new("auvmpc_guidance_manager *"), "not_initialized")):
        request = filled(lib, "auvmpc_schedule_request")
        before = snapshot(lib, request)
        status = lib.status("auvmpc_schedule_request_build", gd.schedule_settings(lib),
                            target, 11.0, lib.reals(state, NX), lib.ffi.NULL, request)
        assert lib.status_name(status) == expected
        assert snapshot(lib, request) == before
