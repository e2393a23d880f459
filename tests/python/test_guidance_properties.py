"""Property tests of the guidance laws and the waypoint manager (include/auvmpc/guidance.h); the
arrival-time scheduler's are in test_schedule_properties.py.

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
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from pyharness import Model, Native
from pyharness import guidance as gd
from pyharness.model import NX, PSI, R, U, V, X, Y
from pyharness.testing import bad_values, big, filled, real, snapshot, status_code

TWO_PI = 2.0 * math.pi

# Example counts: the pure functions are cheap (~0.1 ms a call), the closed loops are not
# (~1500 plant steps each), so each gets what keeps the file well under a minute per real type.
EXAMPLES_GEOMETRY = 200
EXAMPLES_LOOP = 25
EXAMPLES_KINEMATIC = 40
EXAMPLES_MANAGER = 150
EXAMPLES_BAD = 120


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def reals(lib: Native, values: Any) -> np.ndarray:
    return np.asarray(values, dtype=lib.np_dtype).astype(np.float64)


def angle_error(a: float, b: float) -> float:
    """|a - b| as angles: the distance on the circle, in float64 (a wrap to (-pi, pi] may put
    equal angles on opposite sides of +-pi)."""
    return abs(math.remainder(a - b, TWO_PI))


coords = _floats(-1000.0, 1000.0)
angles = _floats(-math.pi, math.pi)
laws = st.sampled_from(sorted(gd.LAWS))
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


# ---- bad input: the right status and nothing written ----------------------------------------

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
