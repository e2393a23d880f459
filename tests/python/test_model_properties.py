"""Property tests of the C model (include/auvmpc/model.h) over physically meaningful states.

Every tolerance follows from the machine epsilon of the library's real type; each says where
it comes from. The Python code here computes nothing the library is tested for except as an
independent check (the finite-difference Jacobian, the energy, the rotated frame).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pyharness import Model
from pyharness.model import D2, D4, FT, NU, NX, PSI, R, U, V, X, Y
from pyharness.params import read_document
from pyharness.testing import as_real, assert_within, f64, jacobian_term_scale, term_scale

_BOUNDS = read_document()["bounds"]
THRUST_MAX = float(_BOUNDS["F_T"][1])
RUDDER_MAX = math.radians(15.0)
EXAMPLES = 150


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


# Velocities over the speed range of the vehicle (reverse to beyond full thrust), headings all
# round, positions anywhere in a 2 km box.
velocities = st.tuples(_floats(-0.5, 3.0), _floats(-1.0, 1.0), _floats(-0.5, 0.5))
states = st.tuples(_floats(-1000.0, 1000.0), _floats(-1000.0, 1000.0), _floats(-math.pi, math.pi),
                   velocities).map(lambda s: np.array([*s[:3], *s[3]]))
inputs = st.tuples(_floats(*map(float, _BOUNDS["F_T"])), _floats(-RUDDER_MAX, RUDDER_MAX),
                   _floats(-RUDDER_MAX, RUDDER_MAX)).map(np.array)
currents = st.one_of(st.none(), st.tuples(_floats(0.0, 1.5), _floats(-math.pi, math.pi)))
angles = _floats(-math.pi, math.pi)


# ---- analytic Jacobians ----------------------------------------------------------------------

# Length over which f changes by its own size, per argument [x, y, psi, u, v, r, F_T, d2, d4]:
# angles 1 rad; velocities 0.1 m/s (the surge drag has tanh(10 u), the rudder sideslip
# U_f^2 atan(v/U_f) varies on the scale U_f >= 0.1 m/s drawn below); thrust its bound.
FD_SCALES = np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1, THRUST_MAX, 1.0, 1.0])


def central_differences(model: Model, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """6 x 9 central-difference Jacobian [df/dx, df/du] of the controller's model.

    Steps h_j = eps^(1/3) s_j balance the truncation error h^2 |f'''| / 6 against the rounding
    error eps |f| / h. The perturbed arguments are rounded to the real type and the step is the
    difference of what C received, computed exactly in float64."""
    real = model.native.np_dtype
    z = as_real(model, np.concatenate([x, u]))
    columns = []
    for j, scale in enumerate(FD_SCALES):
        plus, minus = z.copy(), z.copy()
        plus[j] = real(z[j] + model.native.eps ** (1.0 / 3.0) * scale)
        minus[j] = real(z[j] - model.native.eps ** (1.0 / 3.0) * scale)
        df = (f64(model.controller_derivative(plus[:NX], plus[NX:])) -
              f64(model.controller_derivative(minus[:NX], minus[NX:])))
        columns.append(df / (float(plus[j]) - float(minus[j])))
    return np.column_stack(columns)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs)
def test_analytic_jacobians_match_central_differences(model: Model, x: np.ndarray,
                                                      u: np.ndarray) -> None:
    # At rest U_f^2 atan(v/U_f) is C^1 but not C^2, so a central difference is not second-order
    # accurate there: stay 0.1 m/s (the FD scale of the velocities) away from it.
    assume(math.hypot(x[U], x[V]) >= 0.1)
    check_jacobians(model, x, u)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs)
def test_cross_flow_jacobians_match_central_differences(cross_flow_model: Model, x: np.ndarray,
                                                        u: np.ndarray) -> None:
    """The same with the cross-flow drag: |v| v is C^1 (derivative 2 |v|) but not C^2 at
    v = 0, where a central difference of step h errs by O(h) instead of O(h^2); it is exact
    for the quadratic on either side, so only steps that cross 0 are left out."""
    step = 2.0 * cross_flow_model.native.eps ** (1.0 / 3.0) * FD_SCALES[V]
    assume(math.hypot(x[U], x[V]) >= 0.1)
    assume(abs(x[V]) > step and abs(x[R]) > step)
    check_jacobians(cross_flow_model, x, u)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs)
def test_lift_jacobians_match_central_differences(lift_model: Model, x: np.ndarray,
                                                  u: np.ndarray) -> None:
    """The same with the cross-flow drag and the speed-proportional lift on together: the
    lift's u v and u r are smooth, so only the cross-flow's steps across v = 0, r = 0 are
    left out."""
    step = 2.0 * lift_model.native.eps ** (1.0 / 3.0) * FD_SCALES[V]
    assume(math.hypot(x[U], x[V]) >= 0.1)
    assume(abs(x[V]) > step and abs(x[R]) > step)
    check_jacobians(lift_model, x, u)


def check_jacobians(model: Model, x: np.ndarray, u: np.ndarray) -> None:
    x, u = as_real(model, x), as_real(model, u)
    dfdx, dfdu = model.jacobians(x, u)
    analytic = f64(np.hstack([dfdx, dfdu]))
    fd = central_differences(model, x, u)
    # Error of fd[i, j] with h = eps^(1/3) s_j and F_i = |f_i| + sum_j |fd_ij| s_j, the size of
    # the change of f_i over the natural scales of its arguments:
    #   rounding  ~ c eps F_i / h_j    = c eps^(2/3) F_i / s_j, c ~ 1-3 rounded operations' worth
    #   truncation  h_j^2 |f'''| / 6   <= eps^(2/3) F_i / (6 s_j), as |f'''| <~ F_i / s_j^3.
    # A factor 4 covers c + 1/6 for c up to ~3.8 (3000 random points gave at most 0.85).
    eps23 = model.native.eps ** (2.0 / 3.0)
    row_scale = np.abs(f64(model.controller_derivative(x, u))) + np.abs(fd) @ FD_SCALES
    tolerance = 4.0 * eps23 * row_scale[:, None] / FD_SCALES[None, :]
    assert_within(model, analytic, fd, tolerance)


lambdas = st.tuples(_floats(-10, 10), _floats(-10, 10), _floats(-10, 10))


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, lam=lambdas)
def test_kinetics_kernels_agree_with_checked_calls(model: Model, x: np.ndarray, u: np.ndarray,
                                                   lam: tuple[float, float, float]) -> None:
    """The unchecked kernels of the solver's sweeps are the checked model: the acceleration
    bit for bit, the vector-Jacobian products equal J^T lambda of the analytic Jacobian."""
    check_kernels(model, x, u, lam)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, lam=lambdas)
def test_cross_flow_kernels_agree_with_checked_calls(cross_flow_model: Model, x: np.ndarray,
                                                     u: np.ndarray,
                                                     lam: tuple[float, float, float]) -> None:
    """The same with the cross-flow drag (the VJP adds its terms as the Jacobian does), which
    the central differences above check against f itself."""
    check_kernels(cross_flow_model, x, u, lam)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, lam=lambdas)
def test_lift_kernels_agree_with_checked_calls(lift_model: Model, x: np.ndarray, u: np.ndarray,
                                               lam: tuple[float, float, float]) -> None:
    """The same with cross-flow and lift (the VJP adds the lift's u, v and r columns as the
    Jacobian does)."""
    check_kernels(lift_model, x, u, lam)


def check_kernels(model: Model, x: np.ndarray, u: np.ndarray,
                  lam: tuple[float, float, float]) -> None:
    x, u, lam_r = as_real(model, x), as_real(model, u), as_real(model, np.array(lam))
    nu = x[[U, V, R]]
    np.testing.assert_array_equal(model.kinetics(nu, u), model.controller_derivative(x, u)[U:])
    dfdx, dfdu = model.jacobians(x, u)
    j_nu, j_in = f64(dfdx[U:, U:]), f64(dfdu[U:, :])
    out_nu, out_in = model.kinetics_vjp(nu, u, lam_r)
    # Both are M^-1 times the force derivatives, grouped differently, so an entry of J that
    # cancels (e.g. the Munk moment against N_v) is rounded differently in each: 16 eps of
    # the terms of J weighted by |lambda| (two short sums of products, rounded a few times).
    terms = jacobian_term_scale(model, x, u)[U:, U:]
    for out, jac, scale in ((out_nu, j_nu, terms[:, :3]), (out_in, j_in, terms[:, 3:])):
        bound = 16.0 * model.native.eps * (scale.T @ np.abs(f64(lam_r)))
        assert_within(model, out, jac.T @ f64(lam_r), bound)


# ---- energy ----------------------------------------------------------------------------------

def kinetic_energy(model: Model, nu: np.ndarray) -> np.ndarray:
    """1/2 nu^T M nu (rows of @p nu), M as the library derived it."""
    nu = f64(nu)
    return 0.5 * np.einsum("...i,ij,...j->...", nu, f64(model.M), nu)


@settings(deadline=None, max_examples=EXAMPLES)
@given(nu=velocities, psi=angles)
def test_unforced_power_is_not_positive(model: Model, nu: tuple[float, float, float],
                                        psi: float) -> None:
    """With no thrust, no rudder and no current, nu^T M nu_dot = nu^T (-C nu - D nu - D_q +
    rudder sideslip lift) <= 0: C is skew and D, D_q and the sideslip lift dissipate."""
    x = as_real(model, np.array([0.0, 0.0, psi, *nu]))
    zero = np.zeros(NU)
    power = f64(x[U:]) @ f64(model.M) @ f64(model.derivative(x, zero)[U:])
    # Rounding: nu_dot_i carries a few eps of its term scale; 8 eps of |nu|^T |M| scale.
    scale = np.abs(f64(x[U:])) @ np.abs(f64(model.M)) @ term_scale(model, x, zero)[U:]
    assert power <= 8.0 * model.native.eps * scale


@settings(deadline=None, max_examples=EXAMPLES // 3)
@given(nu=velocities, psi=angles)
def test_unforced_kinetic_energy_never_increases(model: Model, nu: tuple[float, float, float],
                                                 psi: float) -> None:
    """RK4 at the control period keeps the unforced vehicle losing energy at every step."""
    x0 = np.array([0.0, 0.0, psi, *nu])
    trajectory = model.simulate(x0, np.zeros(NU), dt=0.1, steps=100)
    energy = kinetic_energy(model, trajectory[:, U:])
    # Each stored velocity is rounded to relative eps, so E is known to ~2 eps relative; with
    # the rounding of the RK4 update itself, 8 eps of E bounds the noise of one step.
    growth = np.diff(energy) - 8.0 * model.native.eps * energy[:-1]
    assert np.all(growth <= 0.0), f"energy rose at step {int(np.argmax(growth))}"


# ---- symmetries ------------------------------------------------------------------------------

def mirrored(vector: np.ndarray, flip: list[int]) -> np.ndarray:
    out = vector.copy()
    out[flip] = -out[flip]
    return out


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, current=currents)
def test_mirror_image_mirrors_the_derivative(model: Model, x: np.ndarray, u: np.ndarray,
                                             current: tuple[float, float] | None) -> None:
    """Reflecting in the x axis of NED (y, psi, v, r, both rudders and the current's direction
    change sign) reflects the motion. Negation is exact and every operation of the model is odd
    or even in the flipped quantities (sin, atan odd; cos, tanh(10 u) u^2 even), so the
    reflected derivative is equal bit for bit: a port turn mirrors a starboard turn exactly."""
    check_mirror(model, x, u, current)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, current=currents)
def test_cross_flow_mirror_image_mirrors_the_derivative(
        cross_flow_model: Model, x: np.ndarray, u: np.ndarray,
        current: tuple[float, float] | None) -> None:
    """The same with the cross-flow drag: |v| v and |r| r are odd, exactly (fabs is exact)."""
    check_mirror(cross_flow_model, x, u, current)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, current=currents)
def test_lift_mirror_image_mirrors_the_derivative(
        lift_model: Model, x: np.ndarray, u: np.ndarray,
        current: tuple[float, float] | None) -> None:
    """The same with cross-flow and lift: u v and u r are odd in the flipped v and r, exactly."""
    check_mirror(lift_model, x, u, current)


def check_mirror(model: Model, x: np.ndarray, u: np.ndarray,
                 current: tuple[float, float] | None) -> None:
    x, u = as_real(model, x), as_real(model, u)
    flip_x, flip_u = [Y, PSI, V, R], [D2, D4]
    mirror_current = None if current is None else (current[0], -current[1])
    xdot = model.derivative(x, u, current)
    xdot_mirror = model.derivative(mirrored(x, flip_x), mirrored(u, flip_u), mirror_current)
    np.testing.assert_array_equal(xdot_mirror, mirrored(xdot, flip_x))


def rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, current=currents, theta=angles,
       shift=st.tuples(_floats(-1000.0, 1000.0), _floats(-1000.0, 1000.0)))
def test_dynamics_are_invariant_under_rotation_and_translation_of_ned(
        model: Model, x: np.ndarray, u: np.ndarray, current: tuple[float, float] | None,
        theta: float, shift: tuple[float, float]) -> None:
    """Turning the NED frame by theta and moving its origin (the heading and the current's
    direction turn along) leaves the body accelerations as they were and turns the position
    rates by theta."""
    x, u = as_real(model, x), as_real(model, u)
    moved = x.copy()
    moved[[X, Y]] = rotation(theta) @ f64(x[[X, Y]]) + np.array(shift)
    moved[PSI] = x[PSI] + theta
    moved = as_real(model, moved)
    turned_current = None if current is None else (current[0], current[1] + theta)
    xdot = f64(model.derivative(x, u, current))
    xdot_moved = f64(model.derivative(moved, u, turned_current))
    # The two calls see angles that differ by the rounding of psi + theta and of the current's
    # direction + theta: delta <= eps (|psi| + |direction| + 2 |theta|) rad.
    eps = model.native.eps
    delta = eps * (abs(float(x[PSI])) + 2.0 * abs(theta) +
                   (0.0 if current is None else abs(current[1])))
    if current is None:
        # The body dynamics do not read psi at all without current: equal bit for bit.
        np.testing.assert_array_equal(xdot_moved[U:], xdot[U:])
    else:
        # delta turns the body current (speed V) by V delta, which moves f by at most
        # (|J_nu| 1 + |r|) V delta; the two evaluations round differently by a few eps of the
        # term scale (velocities over ground plus V). Factor 8 on both.
        speed = current[0]
        j_nu = np.abs(f64(model.jacobians(x, u)[0][U:, U:]))
        shift_bound = (j_nu @ np.ones(3) + abs(float(x[R]))) * speed * delta
        rounding = eps * (term_scale(model, x, u)[U:] + j_nu @ np.full(3, speed))
        assert_within(model, xdot_moved[U:], xdot[U:], 8.0 * (shift_bound + rounding))
    # R(psi + theta) nu against R(theta) R(psi) nu: delta plus a few eps of libm and of the
    # products, on the speed |u| + |v|.
    speed_over_ground = abs(float(x[U])) + abs(float(x[V]))
    assert_within(model, xdot_moved[[X, Y]], rotation(theta) @ xdot[[X, Y]],
                  (delta + 8.0 * eps) * speed_over_ground)
    assert xdot_moved[PSI] == xdot[PSI]


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, delta=_floats(-RUDDER_MAX, RUDDER_MAX), current=currents)
def test_equal_rudders_neither_sway_nor_yaw(model: Model, x: np.ndarray, u: np.ndarray,
                                            delta: float,
                                            current: tuple[float, float] | None) -> None:
    """Only delta2 - delta4 steers (d2 = d4 acts on roll, absent in 3 DOF): deflecting both
    rudders by the same angle changes nothing, exactly, since the model sees their difference
    (0 either way). From straight motion (v = r = 0) it produces no sway and no yaw."""
    x = as_real(model, x)
    equal = as_real(model, np.array([u[FT], delta, delta]))
    centred = as_real(model, np.array([u[FT], 0.0, 0.0]))
    np.testing.assert_array_equal(model.controller_derivative(x, equal),
                                  model.controller_derivative(x, centred))
    np.testing.assert_array_equal(model.derivative(x, equal, current),
                                  model.derivative(x, centred, current))
    straight = x.copy()
    straight[[V, R]] = 0.0
    accelerations = model.controller_derivative(straight, equal)
    assert accelerations[V] == 0.0 and accelerations[R] == 0.0


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, direction=angles)
def test_still_water_plant_is_the_controller_model(model: Model, x: np.ndarray, u: np.ndarray,
                                                   direction: float) -> None:
    """No current and a current of speed 0 (any direction) give the controller's model."""
    x, u = as_real(model, x), as_real(model, u)
    expected = model.controller_derivative(x, u)
    np.testing.assert_array_equal(model.derivative(x, u, None), expected)
    np.testing.assert_array_equal(model.derivative(x, u, (0.0, direction)), expected)


@settings(deadline=None, max_examples=EXAMPLES)
@given(x=states, u=inputs, current=st.tuples(_floats(0.0, 1.5), angles))
def test_current_enters_as_water_relative_velocity(model: Model, x: np.ndarray, u: np.ndarray,
                                                   current: tuple[float, float]) -> None:
    """Independent check of the plant in a constant current: its body acceleration is the
    still-water one at the water-relative velocity nu - nu_c, plus the turning of the body
    current d/dt [u_c, v_c] = [r v_c, -r u_c]; positions move with the velocity over ground."""
    x, u = as_real(model, x), as_real(model, u)
    speed, direction = current
    relative = float(direction) - float(x[PSI])
    uc, vc = speed * math.cos(relative), speed * math.sin(relative)
    water = x.copy()
    water[U], water[V] = x[U] - uc, x[V] - vc
    water = as_real(model, water)
    still = f64(model.controller_derivative(water, u))
    expected = still[U:] + float(x[R]) * np.array([vc, -uc, 0.0])
    got = f64(model.derivative(x, u, current))
    # The water-relative velocity is rounded to the real type here and there (eps of |nu| +
    # speed); its effect on f is bounded by the term scale; 8 eps of both, as above.
    eps = model.native.eps
    scale = term_scale(model, water, u)[U:] + abs(float(x[R])) * speed
    velocity = np.abs(f64(x[[U, V]])).sum() + speed
    jac_speed = np.abs(f64(model.jacobians(water, u)[0][U:, U:])) @ np.full(3, velocity)
    assert_within(model, got[U:], expected, 8.0 * eps * (scale + jac_speed))
    c, s = math.cos(float(x[PSI])), math.sin(float(x[PSI]))
    over_ground = np.array([c * x[U] - s * x[V], s * x[U] + c * x[V]], dtype=np.float64)
    assert_within(model, got[[X, Y]], over_ground, 8.0 * eps * velocity)


# ---- propulsion ------------------------------------------------------------------------------

@settings(deadline=None, max_examples=EXAMPLES)
@given(speed=_floats(-3.0, 3.0))
def test_steady_speed_inverts_thrust_for_speed(model: Model, speed: float) -> None:
    """The bisection of steady_surge_speed inverts thrust_for_surge_speed. The C search stops at
    AUVMPC_TOL (1e-12 double, 1e-5 float), below sqrt(eps) of either type; the resistance is
    monotone with slope >= -X_u > 0, so the speed is well conditioned."""
    speed = float(as_real(model, np.array(speed)))
    thrust = model.thrust_for_surge_speed(speed)
    back = model.steady_surge_speed(thrust)
    assert abs(back - speed) <= math.sqrt(model.native.eps) * max(abs(speed), 1.0)


@settings(deadline=None, max_examples=EXAMPLES)
@given(low=_floats(-THRUST_MAX, THRUST_MAX), high=_floats(-THRUST_MAX, THRUST_MAX))
def test_steady_speed_rises_with_thrust(model: Model, low: float, high: float) -> None:
    low, high = sorted((low, high))
    assume(high - low >= 1e-3 * THRUST_MAX)
    assert model.steady_surge_speed(low) < model.steady_surge_speed(high)


@settings(deadline=None, max_examples=EXAMPLES)
@given(thrust=_floats(-THRUST_MAX, THRUST_MAX))
def test_propeller_speed_gives_the_thrust(model: Model, thrust: float) -> None:
    """Eq. 11 inverted: rho K_T D_p^4 n |n| = F_T, computed independently from the parameters."""
    thrust = float(as_real(model, np.array(thrust)))
    p = model.ptr.p
    n = model.propeller_speed(thrust)
    # sqrt, a division and D_p^4: a few rounded operations on n^2; 16 eps relative.
    assert_within(model, p.rho * p.K_T * p.D_p**4 * n * abs(n), thrust,
                  16.0 * model.native.eps * abs(thrust))
    assert model.propeller_speed(-thrust) == -n
