"""Property tests of the guidance laws, the waypoint manager (include/auvmpc/guidance.h) and the
arrival-time scheduler (include/auvmpc/schedule.h).

Every tolerance is derived from the machine epsilon ``eps`` of the library's real type and the
magnitudes of the example at hand; each says where it comes from. Inputs are rounded to the real
type before anything is computed from them in Python, so a reference sees what C saw, and every
Python reference is computed in float64 (its own error is then negligible next to ``eps`` of
either real type, except where a comment says otherwise).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from pyharness import Model, Native
from pyharness import guidance as gd
from pyharness.model import NX, PSI, R, U, V, X, Y

TWO_PI = 2.0 * math.pi
SENTINEL_BYTE = 0xA5

# Example counts: the pure functions are cheap (~0.1 ms a call), the closed loops are not
# (~1500 plant steps each), so each gets what keeps the file well under a minute per real type.
EXAMPLES_GEOMETRY = 200
EXAMPLES_LOOP = 25
EXAMPLES_KINEMATIC = 40
EXAMPLES_MANAGER = 150
EXAMPLES_SCHEDULE = 200
EXAMPLES_SCHEDULE_REFERENCE = 100
EXAMPLES_BAD = 120


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def real(lib: Native, value: float) -> float:
    """@p value rounded to the library's real type (as C receives it), back as a float64."""
    return float(lib.np_dtype(value))


def reals(lib: Native, values: Any) -> np.ndarray:
    return np.asarray(values, dtype=lib.np_dtype).astype(np.float64)


def angle_error(a: float, b: float) -> float:
    """|a - b| as angles: the distance on the circle, in float64 (a wrap to (-pi, pi] may put
    equal angles on opposite sides of +-pi)."""
    return abs(math.remainder(a - b, TWO_PI))


coords = _floats(-1000.0, 1000.0)
angles = _floats(-math.pi, math.pi)
laws = st.sampled_from(sorted(gd.LAWS))
presets = st.sampled_from(sorted(gd.PRESETS))
velocities = st.tuples(_floats(-0.5, 3.0), _floats(-1.0, 1.0), _floats(-0.5, 0.5))


@st.composite
def scenes(draw: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(from, to, state): a leg of 10..1000 m anywhere in a 2 km box, a vehicle anywhere in it
    with any heading and a velocity of the vehicle's range."""
    x0, y0 = draw(coords), draw(coords)
    course, length = draw(angles), draw(_floats(10.0, 1000.0))
    start = np.array([x0, y0, 0.0])
    end = np.array([x0 + length * math.cos(course), y0 + length * math.sin(course), 100.0])
    u, v, r = draw(velocities)
    state = np.array([draw(coords), draw(coords), draw(angles), u, v, r])
    return start, end, state


def rotate(points: np.ndarray, phi: float, shift: np.ndarray) -> np.ndarray:
    """Rotation by @p phi about the origin, then the translation @p shift (x, y columns)."""
    c, s = math.cos(phi), math.sin(phi)
    out = np.array(points, dtype=np.float64)
    out[..., 0] = c * points[..., 0] - s * points[..., 1] + shift[0]
    out[..., 1] = s * points[..., 0] + c * points[..., 1] + shift[1]
    return out


# ---- invariance of the guidance laws ---------------------------------------------------------

@settings(max_examples=EXAMPLES_GEOMETRY)
@given(scene=scenes(), law=laws, lookahead=_floats(1.0, 50.0), phi=angles,
       shift=st.tuples(coords, coords))
def test_guidance_is_invariant_under_rotation_and_translation(
        lib: Native, scene: tuple[np.ndarray, np.ndarray, np.ndarray], law: str,
        lookahead: float, phi: float, shift: tuple[float, float]) -> None:
    """Rotating the whole scene by phi and translating it (both waypoints and the vehicle;
    heading + phi, body velocities unchanged) shifts chi_d and psi_d by phi and leaves along,
    cross, length, distance and beta unchanged."""
    start, end, state = (reals(lib, a) for a in scene)
    lookahead = real(lib, lookahead)
    points = np.array([start[:2], end[:2], state[:2]])
    moved = reals(lib, rotate(points, phi, np.array(shift)))
    state2 = state.copy()
    state2[[X, Y]] = moved[2]
    state2[PSI] = real(lib, math.remainder(state[PSI] + phi, TWO_PI))
    start2 = np.array([*moved[0], start[2]])
    end2 = np.array([*moved[1], end[2]])
    a = gd.guidance_compute(lib, law, lookahead, start, end, state)
    b = gd.guidance_compute(lib, law, lookahead, start2, end2, state2)

    eps = lib.eps
    scale = max(1.0, float(np.max(np.abs(points))), float(np.max(np.abs(moved))))
    length = math.hypot(*(end[:2] - start[:2]))
    reach = max(math.hypot(*(state[:2] - start[:2])), math.hypot(*(state[:2] - end[:2])))
    # Lengths. Per scene, every coordinate is off its exact rotated value by <= 4 eps S (the
    # float64 rotation, 3 roundings of terms <= S, and the rounding to the real type), so the
    # leg vector by <= 16 eps S including C's subtraction, which turns its direction by
    # <= 16 eps S / L; a projection over a reach D then moves by <= 16 eps S D / L, plus the
    # moved vehicle (8 eps S) and C's own roundings of dx, dy and the sums (<= 8 eps S + 8 eps
    # D <= 32 eps S). Both scenes err: 2 (16 eps S D / L + 32 eps S) <= 64 eps S (1 + D / L).
    tol_len = 64.0 * eps * scale * (1.0 + reach / length)
    for name in ("along", "cross", "length", "distance"):
        assert abs(getattr(a, name) - getattr(b, name)) <= tol_len, (name, a, b)
    # beta = asin(v / U) sees the same u and v bits in both scenes: identical.
    assert a.beta == b.beta
    # Angles. The leg course turns by <= 16 eps S / L per scene and atan2 and the two wraps add
    # <= 3 ulp of pi each (6 eps pi); LOS adds atan'(.) <= 1 times the cross-track error over
    # Delta (tol_len / Delta for both scenes together); pure pursuit aims along a vector whose
    # components are off by <= 16 eps S, so turns by <= 16 eps S / distance to the waypoint.
    if law == "los":
        tol_angle = 2.0 * (16.0 * eps * scale / length + 6.0 * eps * math.pi) + tol_len / lookahead
    else:
        near = min(a.distance, b.distance)
        assume(near >= 1.0)  # at the waypoint the bearing is undefined (tested separately)
        tol_angle = 2.0 * (16.0 * eps * scale / near + 6.0 * eps * math.pi)
    assert angle_error(b.chi_d, a.chi_d + phi) <= tol_angle, (a, b)
    assert angle_error(b.psi_d, a.psi_d + phi) <= tol_angle, (a, b)
    assert angle_error(b.course, a.course + phi) <= 2.0 * (16.0 * eps * scale / length +
                                                             6.0 * eps * math.pi)


@settings(max_examples=EXAMPLES_GEOMETRY)
@given(scene=scenes(), law=laws, lookahead=_floats(1.0, 50.0))
def test_guidance_mirror_symmetry(lib: Native, scene: tuple[np.ndarray, np.ndarray, np.ndarray],
                                  law: str, lookahead: float) -> None:
    """Reflecting the scene across the x (north) axis (y -> -y, psi -> -psi, v -> -v,
    r -> -r) negates chi_d, psi_d, beta, the course and the cross-track error and keeps along,
    length and distance."""
    start, end, state = (reals(lib, a) for a in scene)
    lookahead = real(lib, lookahead)
    flip = np.array([1.0, -1.0, 1.0])
    state2 = state * np.array([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])
    a = gd.guidance_compute(lib, law, lookahead, start, end, state)
    b = gd.guidance_compute(lib, law, lookahead, start * flip, end * flip, state2)
    # Negation is exact and IEEE rounding is symmetric, so C's differences, products and sums
    # of the mirrored scene are the exact negatives (or equals) of the original's: the lengths
    # must agree bit for bit.
    assert (b.along, b.length, b.distance) == (a.along, a.length, a.distance)
    assert b.cross == -a.cross
    # The angles come from atan2, atan and asin; the test does not rely on libm being exactly
    # odd: each may differ from the negated value by <= 2 ulp (of at most pi), and the sum and
    # the wraps add <= 2 ulp of pi more: 4 eps pi.
    if law == "pp":
        assume(a.distance >= 1.0)
    tol = 4.0 * lib.eps * math.pi
    assert angle_error(b.course, -a.course) <= tol
    assert abs(b.beta + a.beta) <= tol
    assert angle_error(b.chi_d, -a.chi_d) <= tol
    assert angle_error(b.psi_d, -a.psi_d) <= tol


@settings(max_examples=EXAMPLES_GEOMETRY)
@given(scene=scenes(), lookahead=_floats(1.0, 50.0))
def test_pure_pursuit_points_at_the_waypoint(lib: Native, scene: tuple[np.ndarray, ...],
                                             lookahead: float) -> None:
    """With v = 0, pure pursuit asks for the bearing atan2(y_wp - y, x_wp - x) and psi_d =
    chi_d (no crab angle); sitting on the waypoint it keeps the leg course."""
    start, end, state = (reals(lib, a) for a in scene)
    state[V] = 0.0
    ref = gd.guidance_compute(lib, "pp", lookahead, start, end, state)
    assume(ref.distance >= 1.0)
    bearing = math.atan2(end[1] - state[1], end[0] - state[0])
    # C rounds the two differences (each turns the direction by <= eps / 2), atan2 errs by
    # <= 2 ulp of at most pi and the wrap is exact: <= eps + 2 eps pi <= 4 eps pi.
    assert angle_error(ref.chi_d, bearing) <= 4.0 * lib.eps * math.pi
    assert ref.beta == 0.0
    assert ref.psi_d == ref.chi_d  # wrap(chi_d - 0) of a wrapped angle is itself
    on_top = state.copy()
    on_top[[X, Y]] = end[:2]
    ref = gd.guidance_compute(lib, "pp", lookahead, start, end, on_top)
    assert ref.distance == 0.0 and ref.chi_d == ref.course


# ---- LOS drives the cross-track error to zero -----------------------------------------------

RUDDER_LIMIT = math.radians(15.0)
CRUISE = 1.8


@settings(max_examples=EXAMPLES_LOOP)
@given(offset=_floats(-40.0, 40.0), heading_error=angles, course=angles,
       start=st.tuples(_floats(-500.0, 500.0), _floats(-500.0, 500.0)),
       lookahead=_floats(5.0, 15.0))
def test_los_closed_loop_with_the_plant_removes_the_cross_track_error(
        lib: Native, model: Model, offset: float, heading_error: float, course: float,
        start: tuple[float, float], lookahead: float) -> None:
    """The C plant (no current) at constant cruise thrust, steered by a PD heading autopilot
    (rudders +-delta on the heading error to psi_d, limited to 15 deg) toward LOS, starting up
    to 40 m off a long leg with any heading and cruise speed: the envelope of |e| shrinks
    window by window and after 150 s the error is gone."""
    c, s = math.cos(course), math.sin(course)
    a = np.array([start[0], start[1], 0.0])
    b = np.array([start[0] + 3000.0 * c, start[1] + 3000.0 * s, 1000.0])
    # 50 m down the leg, `offset` to starboard (positive cross-track error).
    x = np.array([a[0] + 50.0 * c - offset * s, a[1] + 50.0 * s + offset * c,
                  course + heading_error, CRUISE, 0.0, 0.0])
    thrust = model.thrust_for_surge_speed(CRUISE)
    dt, steps = 0.1, 1500
    errors = np.empty(steps + 1)
    scale = 0.0
    for k in range(steps + 1):
        ref = gd.guidance_compute(lib, "los", lookahead, a, b, x)
        errors[k] = ref.cross
        scale = max(scale, abs(x[X]), abs(x[Y]), abs(a[0]), abs(a[1]))
        if k == steps:
            break
        rudder = float(np.clip(2.0 * math.remainder(ref.psi_d - x[PSI], TWO_PI) - 3.0 * x[R],
                               -RUDDER_LIMIT, RUDDER_LIMIT))
        x = model.rk4_step(x, [thrust, rudder, -rudder], dt).astype(np.float64)
    assert abs(errors[0] - offset) <= 1e-3 + 64.0 * lib.eps * scale  # started where drawn
    # Noise floor of e: C's cross-track error of a position of size P is good to ~4 eps P and
    # the plant rounds the position every step (eps P / 2), so a float run settles at a few
    # eps P (~8 eps P seen, ~0.5 mm at P = 500 m); 32 eps P allows four times that.
    noise = 32.0 * lib.eps * scale
    # Eventually non-increasing, as an envelope: the largest |e| of each 30 s window. The
    # first window holds the start and the turn toward the leg (|e| may grow there), the
    # second must be below it. After that the error oscillates about the leg with a shrinking
    # amplitude (each overshoot ~1/4 of the excursion before, ~10 s apart, but two modes so
    # single overshoots need not shrink): the envelope must drop by 4 per window, a quarter of
    # the slowest decay seen over hundreds of runs (>= 70 per window), until the noise floor.
    window = round(30.0 / dt)
    envelope = [float(np.max(np.abs(errors[j:j + window + 1])))
                for j in range(0, steps, window)]
    assert envelope[1] < envelope[0] or envelope[1] <= noise, envelope
    for earlier, later in zip(envelope[1:], envelope[2:]):
        assert later <= earlier / 4.0 + noise, envelope
    # 40 m at >= 4 per window is below 0.2 m after 150 s, and in fact below a micrometre:
    # 1 mm (plus the noise floor) for the last 10 s leaves orders of magnitude for the drawn
    # lookahead and heading.
    assert np.max(np.abs(errors[-100:])) <= 1e-3 + noise, envelope


@settings(max_examples=EXAMPLES_KINEMATIC)
@given(offset=_floats(-40.0, 40.0), course=angles, speed=_floats(0.5, 3.0),
       lookahead=_floats(2.0, 20.0),
       start=st.tuples(_floats(-500.0, 500.0), _floats(-500.0, 500.0)))
def test_los_kinematic_unicycle_decays_monotonically(lib: Native, offset: float, course: float,
                                                     speed: float, lookahead: float,
                                                     start: tuple[float, float]) -> None:
    """A point that flies chi_d exactly at speed U (held over each step of dt, U dt < Delta):
    LOS aims at the point Delta ahead on the leg, so the next cross-track error is
    e - U dt e / sqrt(e^2 + Delta^2): of the same sign, smaller, and never increasing."""
    lookahead = real(lib, lookahead)
    c, s = math.cos(course), math.sin(course)
    a = np.array([start[0], start[1], 0.0])
    b = np.array([start[0] + 3000.0 * c, start[1] + 3000.0 * s, 1000.0])
    pos = np.array([a[0] + 20.0 * c - offset * s, a[1] + 20.0 * s + offset * c])
    dt = 0.1
    previous = None
    for _ in range(300):
        pos = reals(lib, pos)
        ref = gd.guidance_compute(lib, "los", lookahead, a, b, [*pos, 0.0, speed, 0.0, 0.0])
        scale = max(abs(pos[0]), abs(pos[1]), abs(a[0]), abs(a[1]), abs(b[0]), abs(b[1]))
        # C's cross-track error is good to ~5 eps D (differences, the unit vector, two products
        # and a sum; D <= 130 m the distance from the leg start) and the prediction inherits
        # the previous one's; rounding the new position to the real type moves it by
        # <= eps P / sqrt(2) (P the largest coordinate); chi_d errs by <= 8 eps pi (see the
        # invariance test) over the step U dt. 16 eps P bounds the first three (P > 2000 m).
        tol = 16.0 * lib.eps * scale + 8.0 * lib.eps * math.pi * speed * dt
        if previous is not None:
            e0, predicted = previous
            assert abs(ref.cross - predicted) <= tol, (e0, ref.cross, predicted)
            assert abs(ref.cross) <= abs(e0) + tol
        previous = (ref.cross, ref.cross - speed * dt * ref.cross / math.hypot(ref.cross,
                                                                               lookahead))
        pos = pos + speed * dt * np.array([math.cos(ref.chi_d), math.sin(ref.chi_d)])
    # 300 steps of (1 - U dt / sqrt(e^2 + Delta^2)) from |e| <= 40: far below a metre.
    assert abs(previous[0]) <= 40.0 * (1.0 - speed * dt / math.hypot(40.0, lookahead)) ** 300 \
        + 300 * tol


# ---- the waypoint manager ---------------------------------------------------------------------

@st.composite
def missions(draw: Any) -> tuple[np.ndarray, float]:
    """(N x 3 waypoints, acceptance radius): 2..6 waypoints, legs longer than the radius."""
    radius = draw(_floats(1.0, 30.0))
    count = draw(st.integers(2, 6))
    x, y, t = draw(_floats(-500.0, 500.0)), draw(_floats(-500.0, 500.0)), draw(_floats(0, 100))
    rows = [(x, y, t)]
    for _ in range(count - 1):
        course, length = draw(angles), draw(_floats(1.2 * radius + 1.0, 300.0))
        x, y = x + length * math.cos(course), y + length * math.sin(course)
        t += draw(_floats(1.0, 300.0))
        rows.append((x, y, t))
    return np.array(rows), radius


@st.composite
def tracks(draw: Any, mission: tuple[np.ndarray, float]) -> list[tuple[float, float]]:
    """Vehicle positions: along each leg in order, at 0..1.3 of its length with lateral offsets
    up to 1.5 radii (so waypoints are entered, passed by and overshot), then the waypoints
    themselves in order (which completes any mission) and a few points after."""
    wps, radius = mission
    points = []
    for k in range(1, len(wps)):
        p, q = wps[k - 1, :2], wps[k, :2]
        d = q - p
        normal = np.array([-d[1], d[0]]) / np.linalg.norm(d)
        for f in sorted(draw(st.lists(_floats(0.0, 1.3), min_size=1, max_size=8))):
            side = draw(_floats(-1.5 * radius, 1.5 * radius))
            points.append(tuple(p + f * d + side * normal))
    points += [tuple(w[:2]) for w in wps[1:]]
    points += [tuple(wps[-1, :2] + draw(st.tuples(_floats(-50, 50), _floats(-50, 50))))
               for _ in range(draw(st.integers(1, 3)))]
    return points


@settings(max_examples=EXAMPLES_MANAGER)
@given(data=st.data(), mission=missions(), law=laws)
def test_waypoint_manager_switches_records_and_completes(lib: Native, data: st.DataObject,
                                                         mission: tuple[np.ndarray, float],
                                                         law: str) -> None:
    """Against a float64 model of the rule: a step switches (once) exactly when the vehicle is
    within the acceptance radius of the target or past it along the leg (a miss); the arrival
    is the time of that step; the guidance output is the law on the (new) active leg; after
    the last waypoint every call says MISSION_COMPLETE and steers LOS on the last leg."""
    wps = reals(lib, mission[0])
    radius = real(lib, mission[1])
    track = data.draw(tracks((wps, radius)))
    manager = gd.WaypointManager(lib, wps, radius)
    count = len(wps)
    assert manager.arrivals()[0] == gd.Arrival(True, wps[0, 2], False)
    assert all(a == gd.Arrival(False, 0.0, False) for a in manager.arrivals()[1:])
    active, complete, switch_times, misses = 1, False, {}, 0
    t = wps[0, 2]
    scale = max(float(np.max(np.abs(wps[:, :2]))), float(np.max(np.abs(track))))
    # C computes distance and along in the real type from coordinates of size <= S, so from
    # differences of size <= 2 sqrt(2) S: the distance (a difference, squares, a sum, a square
    # root) is good to ~2 eps of that, the projection (differences, a unit vector good to
    # 2.5 eps, two products and a sum) to ~4 eps of it: <= 12 eps S, 16 eps S with some room.
    # Within that of a threshold either decision is right, and the model then follows C.
    tol = 16.0 * lib.eps * scale
    for point in track:
        t = real(lib, t + data.draw(_floats(0.1, 5.0)))
        state = reals(lib, [point[0], point[1], 0.3, 1.5, 0.1, 0.0])
        out = manager.update(t, state, law, 8.0)
        expect_kind = 0
        if not complete:
            p, q = wps[active - 1, :2], wps[active, :2]
            d = q - p
            length = math.hypot(*d)
            along = float(np.dot(state[:2] - p, d)) / length
            distance = math.hypot(*(q - state[:2]))
            # The kinds the rule allows: inside the circle (1) if possibly within the radius;
            # otherwise passed by (2) if possibly past the end, or none (0) if possibly not.
            if distance <= radius - tol:
                allowed = {1}
            else:
                allowed = {1} if distance <= radius + tol else set()
                if along > length - tol:
                    allowed.add(2)
                if along <= length + tol:
                    allowed.add(0)
            got_kind = 0 if not out.switched else (2 if out.missed else 1)
            assert got_kind in allowed, (point, active, distance, along, length, out)
            expect_kind = got_kind
        assert out.switched == (expect_kind != 0), (point, active, out)
        assert out.missed == (expect_kind == 2)
        if expect_kind:
            switch_times[active] = (t, expect_kind == 2)
            misses += expect_kind == 2
            if active + 1 < count:
                active += 1
            else:
                complete = True
        assert (out.active, out.complete, manager.misses) == (active, complete, misses)
        assert out.status == ("mission_complete" if complete else "ok")
        # The output is the guidance law on the active leg after the switch (the same code on
        # the same numbers: bit for bit); after completion, LOS on the last leg.
        expected = gd.guidance_compute(lib, "los" if complete else law, 8.0, wps[active - 1],
                                       wps[active], state)
        assert out.ref == expected
        for index in range(count):
            arrival = manager.arrival(index)
            if index == 0:
                assert arrival == gd.Arrival(True, wps[0, 2], False)
            elif index in switch_times:
                assert arrival == gd.Arrival(True, *switch_times[index])
            else:
                assert arrival == gd.Arrival(False, 0.0, False)
    event(f"{misses} misses of {count - 1} waypoints")
    # The track ends by visiting every waypoint: the mission is complete, each arrival recorded
    # once at a step time (strictly increasing with the index).
    assert complete and manager.complete
    times = [manager.arrival(i).time for i in range(1, count)]
    assert all(a < b for a, b in zip(times, times[1:]))
    out = manager.update(real(lib, t + 1.0), [wps[1, 0], wps[1, 1], 0.0, 1.0, 0.0, 0.0], law)
    assert out.status == "mission_complete" and not out.switched and out.active == count - 1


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

def status_code(lib: Native, name: str) -> int:
    return int(getattr(lib.lib, "AUVMPC_STATUS_" + name.upper()))


def filled(lib: Native, ctype: str) -> Any:
    """A new ``ctype *`` with every byte SENTINEL_BYTE."""
    ffi = lib.ffi
    out = ffi.new(ctype + " *")
    size = ffi.sizeof(ctype)
    ffi.memmove(out, bytes([SENTINEL_BYTE]) * size, size)
    return out


def snapshot(lib: Native, cdata: Any) -> bytes:
    return bytes(lib.ffi.buffer(cdata))


def big(lib: Native) -> float:
    """A finite value beyond AUVMPC_BIG (1e30 float, 1e150 double): non-finite to the library."""
    return 2.0e30 if lib.real == "float" else 2.0e150


def bad_values(lib: Native) -> list[float]:
    return [math.nan, math.inf, -math.inf, big(lib), -big(lib)]


@settings(max_examples=EXAMPLES_BAD)
@given(data=st.data(), scene=scenes())
def test_wrap_and_leg_geometry_refuse_bad_input(lib: Native, data: st.DataObject,
                                                scene: tuple[np.ndarray, ...]) -> None:
    """A non-finite angle or coordinate is NON_FINITE, a zero-length leg or a position beyond
    the range OUT_OF_DOMAIN, a NULL pointer INVALID_ARGUMENT; the output keeps its sentinel."""
    start, end, state = scene
    bad = data.draw(st.sampled_from(bad_values(lib)))
    out = filled(lib, "auvmpc_real")
    before = snapshot(lib, out)
    assert gd.wrap_angle_raw(lib, bad, out) == status_code(lib, "non_finite")
    assert gd.wrap_angle_raw(lib, 1.0, None) == status_code(lib, "invalid_argument")
    assert snapshot(lib, out) == before

    values = [*start, *end, state[X], state[Y]]
    where = data.draw(st.integers(0, len(values)))
    expected = "non_finite"
    if where < len(values):
        values[where] = bad
    else:  # a leg of zero length, or a position beyond 1e15 m (double) / 1e14 m (float)
        case = data.draw(st.sampled_from(["zero", "far"]))
        if case == "zero":
            values[3:5] = values[0:2]
        else:
            values[data.draw(st.sampled_from([0, 1, 3, 4, 6, 7]))] = 1e16 * data.draw(
                st.sampled_from([1.0, -1.0]))
        expected = "out_of_domain"
    leg = filled(lib, "auvmpc_guidance_leg")
    before = snapshot(lib, leg)
    status = gd.leg_geometry_raw(lib, values[0:3], values[3:6], values[6], values[7], leg)
    assert lib.status_name(status) == expected
    assert snapshot(lib, leg) == before
    for args in ((None, end, 0.0, 0.0, leg), (start, None, 0.0, 0.0, leg),
                 (start, end, 0.0, 0.0, None)):
        assert gd.leg_geometry_raw(lib, *args) == status_code(lib, "invalid_argument")
    assert snapshot(lib, leg) == before


@settings(max_examples=EXAMPLES_BAD)
@given(data=st.data(), scene=scenes(), law=laws)
def test_guidance_compute_refuses_bad_input(lib: Native, data: st.DataObject,
                                            scene: tuple[np.ndarray, ...], law: str) -> None:
    """Bad states, settings and legs of auvmpc_guidance_compute get their status and the
    reference keeps its sentinel."""
    start, end, state = scene
    settings_ = gd.guidance_settings(lib, law)
    case = data.draw(st.sampled_from(["state", "speed", "law", "lookahead", "min_speed",
                                      "zero_leg", "null"]))
    x = list(state)
    wp_from, wp_to = start, end
    if case == "state":
        x[data.draw(st.integers(0, NX - 1))] = data.draw(st.sampled_from(bad_values(lib)))
        expected = "non_finite"
    elif case == "speed":  # a speed no vehicle has: |u| or |v| beyond 1e6 m/s
        x[data.draw(st.sampled_from([U, V]))] = 2e6 * data.draw(st.sampled_from([1.0, -1.0]))
        expected = "out_of_domain"
    elif case == "law":
        settings_.law = data.draw(st.sampled_from([2, 3, 7, 0x7FFFFFFF]))
        expected = "invalid_argument"
    elif case in ("lookahead", "min_speed"):
        value = data.draw(st.sampled_from([math.nan, math.inf, big(lib), 0.0, -1.0, -1e-3]))
        setattr(settings_, case, value)
        expected = "out_of_domain" if value <= 0.0 else "non_finite"
    elif case == "zero_leg":
        wp_to = start.copy()
        expected = "out_of_domain"
    else:
        expected = "invalid_argument"
    ref = filled(lib, "auvmpc_guidance_ref")
    before = snapshot(lib, ref)
    if case == "null":
        which = data.draw(st.integers(0, 4))
        args: list[Any] = [settings_, start, end, x, ref]
        args[which] = None
        status = gd.guidance_compute_raw(lib, *args)
    else:
        with np.errstate(over="ignore"):  # 2e150 rounds to inf in float: still non-finite
            status = gd.guidance_compute_raw(lib, settings_, wp_from, wp_to, x, ref)
    assert lib.status_name(status) == expected
    assert snapshot(lib, ref) == before


MAX_WAYPOINTS = 64  # AUVMPC_WAYPOINTS_MAX (checked against the struct below)


@settings(max_examples=EXAMPLES_BAD)
@given(data=st.data(), mission=missions())
def test_manager_init_refuses_bad_missions(lib: Native, data: st.DataObject,
                                           mission: tuple[np.ndarray, float]) -> None:
    """Non-finite values are NON_FINITE; times not increasing, waypoints within the radius of
    each other, positions out of range and a radius <= 0 OUT_OF_DOMAIN; a count < 2 or beyond
    AUVMPC_WAYPOINTS_MAX or NULL INVALID_ARGUMENT; the manager keeps its sentinel bytes."""
    assert lib.ffi.typeof("auvmpc_guidance_manager").fields[0][1].type.length == MAX_WAYPOINTS
    wps, radius = mission[0].copy(), mission[1]
    n = len(wps)
    count: int | None = None
    case = data.draw(st.sampled_from(["value", "radius_bad", "radius_sign", "times", "spacing",
                                      "far", "count_low", "count_high", "null"]))
    i = data.draw(st.integers(1, n - 1))
    if case == "value":
        wps[data.draw(st.integers(0, n - 1)), data.draw(st.integers(0, 2))] = data.draw(
            st.sampled_from(bad_values(lib)))
        expected = "non_finite"
    elif case == "radius_bad":
        radius = data.draw(st.sampled_from(bad_values(lib)))
        expected = "non_finite"
    elif case == "radius_sign":
        radius = data.draw(st.sampled_from([0.0, -0.0, -1.0, -radius]))
        expected = "out_of_domain"
    elif case == "times":  # t_i <= t_(i-1): equal or earlier
        wps[i, 2] = wps[i - 1, 2] - data.draw(_floats(0.0, 100.0))
        expected = "out_of_domain"
    elif case == "spacing":  # wp_i within (or exactly at) the radius of wp_(i-1)
        # (at most 99 % of it: exactly on the circle, rounding could decide either way)
        course, f = data.draw(angles), data.draw(_floats(0.0, 0.99))
        wps[i, :2] = wps[i - 1, :2] + f * radius * np.array([math.cos(course), math.sin(course)])
        expected = "out_of_domain"
    elif case == "far":
        wps[data.draw(st.integers(0, n - 1)), data.draw(st.integers(0, 1))] = 1e16
        expected = "out_of_domain"
    elif case == "count_low":
        count = data.draw(st.sampled_from([-1, 0, 1]))
        expected = "invalid_argument"
    elif case == "count_high":
        wps = np.array([(100.0 * k, 0.0, float(k)) for k in range(MAX_WAYPOINTS + 1)])
        radius = 10.0
        count = data.draw(st.sampled_from([MAX_WAYPOINTS + 1, 1000]))
        expected = "invalid_argument"
    else:
        expected = "invalid_argument"
    manager = filled(lib, "auvmpc_guidance_manager")
    before = snapshot(lib, manager)
    with np.errstate(over="ignore"):
        if case == "null":
            status = gd.manager_init_raw(lib, manager, None, n, radius)
            assert gd.manager_init_raw(lib, None, wps, None, radius) == status_code(
                lib, "invalid_argument")
        else:
            status = gd.manager_init_raw(lib, manager, wps, count, radius)
    assert lib.status_name(status) == expected
    assert snapshot(lib, manager) == before
    if case == "count_high":  # the same mission with the largest count is accepted
        assert gd.manager_init_raw(lib, manager, wps, MAX_WAYPOINTS, radius) == 0


@settings(max_examples=EXAMPLES_BAD)
@given(data=st.data(), mission=missions())
def test_manager_calls_refuse_misuse_and_change_nothing(lib: Native, data: st.DataObject,
                                                        mission: tuple[np.ndarray, float]) -> None:
    """An uninitialised (zeroed or garbage) or corrupted manager is NOT_INITIALIZED, NULL
    pointers INVALID_ARGUMENT, a non-finite time or state NON_FINITE, a far position or an
    arrival index out of range OUT_OF_DOMAIN; neither the manager nor any output changes, even
    when the vehicle sits inside the acceptance circle (the step would switch)."""
    ffi = lib.ffi
    wps, radius = mission
    manager = gd.WaypointManager(lib, wps, radius)
    state = [wps[1, 0], wps[1, 1], 0.0, 1.5, 0.0, 0.0]  # on the target: a valid step switches
    settings_ = gd.guidance_settings(lib, data.draw(laws))
    case = data.draw(st.sampled_from(["zeroed", "garbage", "magic", "active", "count",
                                      "null_manager", "null_settings", "null_state", "null_out",
                                      "time", "state", "far", "settings"]))
    target = manager.ptr
    t = 1.0
    expected = {"zeroed": "not_initialized", "garbage": "not_initialized",
                "magic": "not_initialized", "active": "not_initialized",
                "count": "not_initialized", "time": "non_finite", "state": "non_finite",
                "far": "out_of_domain", "settings": "out_of_domain"}.get(case,
                                                                         "invalid_argument")
    if case == "zeroed":
        target = ffi.new("auvmpc_guidance_manager *")
    elif case == "garbage":
        target = filled(lib, "auvmpc_guidance_manager")
    elif case == "magic":
        manager.ptr.magic ^= 1 << data.draw(st.integers(0, 31))
    elif case == "active":
        manager.ptr.active = data.draw(st.sampled_from([-1, 0, len(wps), MAX_WAYPOINTS]))
    elif case == "count":
        manager.ptr.count = data.draw(st.sampled_from([-1, 0, 1, MAX_WAYPOINTS + 1]))
    elif case == "null_manager":
        target = None
    elif case == "null_settings":
        settings_ = None
    elif case == "null_state":
        state = None
    elif case == "time":
        t = data.draw(st.sampled_from(bad_values(lib)))
    elif case == "state":
        state[data.draw(st.integers(0, NX - 1))] = data.draw(st.sampled_from(bad_values(lib)))
    elif case == "far":
        state[data.draw(st.sampled_from([X, Y]))] = 1e16
    elif case == "settings":
        settings_.lookahead = -1.0
    out = None if case == "null_out" else filled(lib, "auvmpc_guidance_output")
    before = snapshot(lib, manager.ptr)
    target_before = None if target is None else snapshot(lib, target)
    out_before = None if out is None else snapshot(lib, out)
    with np.errstate(over="ignore"):
        status = gd.guidance_update_raw(lib, target, settings_, t, state, out)
    assert lib.status_name(status) == expected
    assert snapshot(lib, manager.ptr) == before
    if target is not None:
        assert snapshot(lib, target) == target_before
    if out is not None:
        assert snapshot(lib, out) == out_before
    # The other calls on the same (possibly broken) manager.
    reached, when, missed = filled(lib, "int"), filled(lib, "auvmpc_real"), filled(lib, "int")
    outs = [snapshot(lib, reached), snapshot(lib, when), snapshot(lib, missed)]
    index = 0
    if case in ("zeroed", "garbage", "magic", "active", "count"):
        expected_other = "not_initialized"
    else:
        index = data.draw(st.sampled_from([-1, len(wps), MAX_WAYPOINTS, 1 << 30]))
        expected_other = "out_of_domain"
    manager_arg = ffi.NULL if target is None else target
    if target is None:
        expected_other = "invalid_argument"
    status = lib.status("auvmpc_guidance_manager_arrival", manager_arg, index, reached, when,
                        missed)
    assert lib.status_name(status) == expected_other
    assert [snapshot(lib, reached), snapshot(lib, when), snapshot(lib, missed)] == outs
    if expected_other != "out_of_domain":
        leg = filled(lib, "auvmpc_guidance_leg")
        leg_before = snapshot(lib, leg)
        status = lib.status("auvmpc_guidance_manager_active_leg", manager_arg, 0.0, 0.0, leg)
        assert lib.status_name(status) == expected_other
        assert lib.status_name(lib.status("auvmpc_guidance_manager_check", manager_arg)) == \
            expected_other
        assert snapshot(lib, leg) == leg_before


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
