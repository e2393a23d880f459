"""The pieces of the C/GMRES solver (include/auvmpc/cgmres.h, include/auvmpc/gmres.h) checked
against independent numerical derivatives and numpy, and its refusal of bad input.

* F is the gradient of the discretised cost where the constraint terms vanish (multipliers 0):
  with dt = T / N, u = c + h uh and the stationarity row divided by s = R h^2 + r h,
      dJ / du_{i,j} = dt s_j / h_j F_{i,j}
  (the rows are the normalised derivatives of the Hamiltonian per unit time, and the Euler
  discretisation multiplies every stage by dt).
* The matrix-free product is the Jacobian of the stationarity rows G times v, plus the
  condensed constraint curvature diag = 2 a mu~ (1 + uh^2 / wh^2) of csrc/cgmres_ocp.c.
* The dense GMRES agrees with numpy.linalg.solve, its residual history never increases and
  its reported residual is the true one.

Every tolerance is derived from the machine epsilon of the library's real type and the
finite-difference steps; each says where it comes from.
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pyharness import Model, Native, paths
from pyharness.model import NU, NX
from pyharness.solver import (SATURATED_BITS, SettingsError, Solver, gmres_dense, limits,
                              settings_refusal, settings_struct, validate_settings)

EXAMPLES = 40


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


# The operating range of the autopilot: speeds around cruise, small sway and yaw rate, heading
# errors up to 60 deg from any reference heading.
states = st.tuples(_floats(-math.pi, math.pi), _floats(-60.0, 60.0), _floats(1.2, 2.2),
                   _floats(-0.2, 0.2), _floats(-0.1, 0.1))
seeds = st.integers(0, 2**32 - 1)


def point(model: Model, case: tuple[float, ...], speed: float,
          thrust_offset: float) -> tuple[np.ndarray, tuple[float, float, float]]:
    """(state, reference) of a drawn case: heading psi_d + error, reference thrust that holds
    the reference speed plus an offset."""
    psi_d, error_deg, u, v, r = case
    x = np.array([0.0, 0.0, psi_d + math.radians(error_deg), u, v, r])
    return x, (speed, psi_d, model.thrust_for_surge_speed(speed) + thrust_offset)


def scalings(solver: Solver) -> dict[str, np.ndarray]:
    """The normalisation of cgmres.h from the raw weights: s_j, a_j = r_j h_j / s_j, with the
    rudder rate term's 2 R_rate / dt_p^2 in the rudders' curvature."""
    w = solver.weights()
    rw = np.array([w["thrust"], *w["rudder"]]) + \
        2.0 * np.array([0.0, *w["rudder_rate"]]) / solver.dt**2
    r = np.array(w["dummy"])
    h = solver.half_range
    s = rw * h * h + r * h
    return {"h": h, "c": solver.centre, "r": r, "R": rw, "s": s, "a": r * h / s}


def f64(a: Any) -> np.ndarray:
    return np.asarray(a, dtype=np.float64)


def sweep_noise(lib: Native, steps: int) -> float:
    """Rounding of one normalised row of G: the backward sweep sums N terms of order one
    (after the normalisation by s_j), each after about 8 roundings; rounding errors of a long
    sum grow like sqrt(N) (Higham 2002, Sec. 2.8)."""
    return 8.0 * math.sqrt(steps) * lib.eps


# ---- F is the gradient of the cost ------------------------------------------------------------

# Central-difference steps in normalised input units. The cost is a sum of quadratics of
# smooth functions, so its third derivative is small and the error is dominated by rounding,
# noise_J / delta: the steps are as large as the bounds allow in float (1.5 deg of rudder) and
# far above eps^(1/3) in double. The truncation error is estimated, not assumed (Richardson).
GRADIENT_STEP = {"double": 1.0e-3, "float": 0.1}


@settings(max_examples=EXAMPLES)
@given(case=states, speed=_floats(1.2, 2.0), offset=_floats(-20.0, 20.0), seed=seeds,
       rate=st.sampled_from([0.0, 0.3, 2.0]))
def test_stationarity_rows_are_the_gradient_of_the_cost(lib: Native, model: Model,
                                                        case: tuple[float, ...], speed: float,
                                                        offset: float, seed: int,
                                                        rate: float) -> None:
    """With the rudder rate term too (R_rate @p rate on both rudders, previous rudders up to
    10 deg: the first stage's term)."""
    solver = Solver(lib, model, {"weights": {"rudder_rate": [rate, rate]}}, preset="paper")
    n, dt = solver.steps, solver.dt
    sc = scalings(solver)
    h, r, s = sc["h"], sc["r"], sc["s"]
    x, ref = point(model, case, speed, offset)
    rng = np.random.default_rng(seed)
    # Thrust within 5 N of the reference and dummies near zero keep the cost small (its
    # rounding limits the resolution of the differences in float); rudders up to 10 deg.
    inputs = np.column_stack([ref[2] + rng.uniform(-5.0, 5.0, n),
                              np.radians(rng.uniform(-10.0, 10.0, (n, 2)))])
    dummies = h * rng.uniform(1.0e-4, 1.0e-3, (n, NU))
    zero = np.zeros((n, NU))
    solver.previous_command = [ref[2], *np.radians(rng.uniform(-10.0, 10.0, 2))]
    solver.set_solution(inputs, dummies, zero)
    values, _ = solver.optimality(0.0, x, ref)
    gradient_f = f64(values[:, :NU])  # F rows, normalised
    dummy_part = dt * float(np.sum(r * f64(solver.solution()[1])))

    delta = GRADIENT_STEP[lib.real]

    def cost_at(i: int, j: int, step: float) -> tuple[float, float]:
        """(J, sum |terms of J|) with input j of step i moved by step h_j."""
        moved = inputs.copy()
        moved[i, j] += step * h[j]
        solver.set_solution(moved, dummies, zero)
        value = solver.cost(0.0, x, ref)
        # Every term is positive except the dummy terms: sum |terms| = J + 2 * dummy part.
        return value, abs(value) + 2.0 * dummy_part

    # dJ/duh by central differences with steps delta and 2 delta, in F units (divided by
    # dt s_j: dJ/du = dt s/h F is dJ/duh = dt s F), and the largest sum |terms| of the four
    # costs of each entry.
    fd1, fd2, terms = np.zeros((n, NU)), np.zeros((n, NU)), np.zeros((n, NU))
    for i in range(n):
        for j in range(NU):
            (p1, t1), (m1, t2), (p2, t3), (m2, t4) = (cost_at(i, j, k * delta)
                                                      for k in (1, -1, 2, -2))
            fd1[i, j] = (p1 - m1) / (2 * delta * dt * s[j])
            fd2[i, j] = (p2 - m2) / (4 * delta * dt * s[j])
            terms[i, j] = max(t1, t2, t3, t4)
    # Tolerance, F units:
    #  rounding of J: recursive summation of N + 1 terms each formed with ~10 roundings,
    #    (N + 11) eps sum|terms| (Higham 2002, Sec. 4.2); the difference of two costs divided by
    #    2 delta dt s_j;
    #  truncation: D(2 delta) - D(delta) = 3 delta^2 J'''/6 + O(delta^4), so |D(delta) -
    #    D(2 delta)| bounds three times the truncation error of D(delta) (plus its own noise);
    #  rounding of F itself: sweep_noise; a factor 2 on the estimates.
    noise_j = (n + 11) * lib.eps * terms
    rounding = 2.0 * noise_j / (2.0 * delta * dt * s[None, :])
    tolerance = 2.0 * (rounding + np.abs(fd1 - fd2)) + sweep_noise(lib, n)
    error = np.abs(fd1 - gradient_f)
    assert np.all(error <= tolerance), (
        f"worst ratio {np.max(error / tolerance):.3g}; error by input {error.max(axis=0)}, "
        f"tolerance {tolerance.max(axis=0)}")


# ---- the matrix-free product ------------------------------------------------------------------

# Steps of the dense central-difference Jacobian (normalised units; the product's own step is
# AUVMPC_FD_STEP, 1e-7 in double and 1e-3 in float, see config.h).
JACOBIAN_STEP = {"double": 1.0e-4, "float": 0.03}
CURVATURE_STEP = {"double": 1.0e-3, "float": 0.1}
FD_STEP = {"double": 1.0e-7, "float": 1.0e-3}


@settings(max_examples=EXAMPLES)
@given(case=states, speed=_floats(1.2, 2.0), offset=_floats(-20.0, 20.0), seed=seeds,
       with_multipliers=st.booleans())
def test_product_is_the_jacobian_plus_the_condensed_curvature(
        lib: Native, model: Model, case: tuple[float, ...], speed: float, offset: float,
        seed: int, with_multipliers: bool) -> None:
    solver = Solver(lib, model, preset="paper")
    n = solver.steps
    sc = scalings(solver)
    h, c, r, a = sc["h"], sc["c"], sc["r"], sc["a"]
    x, ref = point(model, case, speed, offset)
    rng = np.random.default_rng(seed)
    uh = rng.uniform(-0.8, 0.8, (n, NU))
    wh = rng.uniform(0.05, 1.0, (n, NU))
    mt = rng.uniform(0.0, 3.0, (n, NU)) if with_multipliers else np.zeros((n, NU))
    inputs, dummies, multipliers = c + h * uh, h * wh, r * mt / h  # raw units of cgmres.h
    solver.set_solution(inputs, dummies, multipliers)
    # The values the solver holds (rounded to its real type), normalised again.
    held_u, held_w, held_mu = (f64(v) for v in solver.solution())
    uh, wh, mt = (held_u - c) / h, held_w / h, held_mu * h / r

    def g(offset_uh: np.ndarray) -> np.ndarray:
        """G = F_u - 2 a mu~ uh: the stationarity rows without the constraint term."""
        moved = held_u + h * offset_uh.reshape(n, NU)
        solver.set_solution(moved, held_w, held_mu)
        values, _ = solver.optimality(0.0, x, ref)
        moved_uh = (f64(solver.solution()[0]) - c) / h
        return (f64(values[:, :NU]) - 2.0 * a * mt * moved_uh).ravel()

    dim = NU * n
    eye = np.eye(dim)
    delta = JACOBIAN_STEP[lib.real]
    jac1 = np.column_stack([(g(delta * e) - g(-delta * e)) / (2 * delta) for e in eye])
    jac2 = np.column_stack([(g(2 * delta * e) - g(-2 * delta * e)) / (4 * delta) for e in eye])
    v = rng.normal(size=dim)
    v /= np.linalg.norm(v)
    tau = CURVATURE_STEP[lib.real]
    g0 = g(np.zeros(dim))
    second = (g(tau * v) - 2.0 * g0 + g(-tau * v)) / tau**2  # G''[v, v]

    solver.set_solution(held_u, held_w, held_mu)
    product = f64(solver.product(0.0, x, ref, v))
    diag = (2.0 * a * mt * (1.0 + uh**2 / wh**2)).ravel()
    error = np.abs(product - jac1 @ v - diag * v)
    # Tolerance (max norm):
    #  forward difference of the product with step h_fd: truncation h_fd/2 |G''[v, v]| and
    #    rounding 2 noise_G / h_fd;
    #  dense Jacobian: rounding noise_G / delta per column times ||v||_1, truncation bounded by
    #    |(J(delta) - J(2 delta)) v| (three times it, see the gradient test);
    #  factor 2 for the second-order terms of these estimates.
    noise = sweep_noise(lib, n) * max(1.0, float(np.max(np.abs(g0))))
    h_fd = FD_STEP[lib.real]
    tolerance = 2.0 * (h_fd / 2 * np.max(np.abs(second)) + 2 * noise / h_fd +
                       np.max(np.abs((jac1 - jac2) @ v)) + noise * np.sum(np.abs(v)) / delta)
    assert np.max(error) <= tolerance, (
        f"max error {np.max(error):.3g} > {tolerance:.3g} at {int(np.argmax(error))}, "
        f"|A v| {np.max(np.abs(product)):.3g}")


# ---- GMRES --------------------------------------------------------------------------------------

def _system(rng: np.random.Generator, n: int, kmax: int) -> tuple[np.ndarray, float]:
    """A well-conditioned random system and, for a Krylov space smaller than n, the rate rho
    of the theorem used below. For kmax >= n: A = Q1 diag(s) Q2 with s in [1, 10]. Otherwise
    A = sigma (I + E) with ||E||_2 = rho <= 0.1: the GMRES polynomial (1 - z/sigma)^k gives
    ||r_k|| <= rho^k ||r_0|| (Saad 2003, Prop. 6.32 in its simplest form)."""
    scale = 10.0 ** rng.uniform(-2.0, 2.0)
    if kmax >= n:
        q1, _ = np.linalg.qr(rng.normal(size=(n, n)))
        q2, _ = np.linalg.qr(rng.normal(size=(n, n)))
        return scale * (q1 * rng.uniform(1.0, 10.0, n)) @ q2, 0.0
    rho = rng.uniform(0.0, 0.1)
    e = rng.normal(size=(n, n))
    e *= rho / np.linalg.norm(e, 2)
    return scale * (np.eye(n) + e), rho


@pytest.fixture(scope="module")
def sizes(lib: Native) -> dict[str, int]:
    return limits(lib)


@settings(max_examples=4 * EXAMPLES)
@given(data=st.data(), seed=seeds, warm=st.booleans())
def test_gmres_matches_numpy(lib: Native, sizes: dict[str, int], data: st.DataObject, seed: int,
                             warm: bool) -> None:
    kmax_max, dim_max = sizes["KMAX_MAX"], sizes["GMRES_DIM_MAX"]
    n = data.draw(st.one_of(st.integers(1, kmax_max), st.integers(1, dim_max)), label="n")
    kmax = data.draw(st.integers(1, kmax_max), label="kmax")
    rng = np.random.default_rng(seed)
    a, rho = _system(rng, n, kmax)
    # b = A x_true with ||x_true|| in [0.1, 10] (A itself spans 1e-2..1e2): the library's
    # breakdown test is not invariant under scaling the unknowns, see
    # test_gmres_is_invariant_under_scaling_the_unknowns.
    x_true = rng.normal(size=n)
    x_true *= 10.0 ** rng.uniform(-1.0, 1.0) / np.linalg.norm(x_true)
    b = a @ x_true
    x0 = rng.normal(size=n) * np.linalg.norm(x_true) / math.sqrt(n) if warm else np.zeros(n)
    x, report, history = gmres_dense(lib, a, b, x0, kmax, 0.0)
    assert report.status == "ok"
    # What the library saw: the data rounded to its real type.
    a_r, b_r, x0_r, x = (f64(np.asarray(v, dtype=lib.np_dtype)) for v in (a, b, x0, x))
    exact = np.linalg.solve(a_r, b_r)
    norm_a = np.linalg.norm(a_r, 2)
    inv_norm = 1.0 / np.linalg.svd(a_r, compute_uv=False)[-1]
    true_residual = float(np.linalg.norm(b_r - a_r @ x))
    initial = float(np.linalg.norm(b_r - a_r @ x0_r))
    m = report.iterations
    # A zero initial guess has residual b: GMRES takes no product for it.
    assert 0 <= m <= kmax and report.operator_calls == m + (1 if np.any(x0_r != 0.0) else 0)
    # Backward stability of MGS-GMRES (Paige, Rozloznik and Strakos 2006): the computed x and
    # the least-squares residual estimate carry errors of c m n eps (||A|| ||x|| + ||b||); with
    # the first residual formed explicitly, c = 4 covers the products and Givens rotations.
    stable = 4.0 * (m + 1) * n * lib.eps * (norm_a * np.linalg.norm(x) + np.linalg.norm(b_r) +
                                            norm_a * np.linalg.norm(x0_r))
    assert abs(report.residual - true_residual) <= stable
    assert abs(report.initial_residual - initial) <= stable
    assert history[0] == report.initial_residual and history[-1] == report.residual
    # |rhs_{k+1}| = |sin| |rhs_k| with |sin| <= 1 up to the rounding of b / sqrt(a^2 + b^2).
    assert np.all(np.diff(f64(history)) <= 4.0 * lib.eps * f64(history[:-1]))
    # The residual reached: exact (to rounding) once the Krylov space is the whole space,
    # rho^kmax of the initial one otherwise (or the happy breakdown: m < kmax, exact again).
    bound = rho**m * initial if (m == kmax and kmax < n) else 0.0
    assert true_residual <= bound + stable
    # x - x* = A^-1 (b - A x): the distance to numpy's solution follows from the residual.
    assert np.linalg.norm(x - exact) <= 1.01 * inv_norm * true_residual + (
        8.0 * n * np.finfo(np.float64).eps * inv_norm * norm_a * np.linalg.norm(exact))


def test_gmres_is_invariant_under_scaling_the_unknowns(lib: Native) -> None:
    """GMRES is linear in b: x(A, c b) = c x(A, b), the same iterations, the same relative
    residual. A = sigma (I + E) with ||E|| = rho: after kmax = 2 iterations ||r|| <= rho^2
    ||b|| (plus the rounding bound of test_gmres_matches_numpy). The new Arnoldi direction has
    a norm of about sigma rho against ||A v|| = sigma, far from negligible; a breakdown test
    against ||b|| (an earlier version of gmres.c) fired once ||b|| exceeded sigma rho / eps."""
    rng = np.random.default_rng(11559)
    n, sigma, rho = 37, 1.0, 1.0e-2
    e = rng.normal(size=(n, n))
    a = sigma * (np.eye(n) + e * rho / np.linalg.norm(e, 2))
    b = rng.normal(size=n)
    b /= np.linalg.norm(b)
    for scale in (1.0, 100.0 * sigma * rho / lib.eps):
        _, report, _ = gmres_dense(lib, a, scale * b, np.zeros(n), 2)
        assert report.iterations == 2, f"stopped after {report.iterations} at ||b|| = {scale:.3g}"
        assert report.residual <= (rho**2 + 4.0 * 3 * n * lib.eps * 2.0) * scale


@settings(max_examples=EXAMPLES)
@given(seed=seeds, tol=_floats(1.0e-3, 0.5))
def test_gmres_early_stop(lib: Native, sizes: dict[str, int], seed: int, tol: float) -> None:
    """With a relative tolerance the iteration stops at the first k with ||r_k|| <= tol ||b||
    (or at kmax), and the history repeats the last residual after the stop."""
    rng = np.random.default_rng(seed)
    n, kmax = sizes["GMRES_DIM_MAX"], sizes["KMAX_MAX"]
    a, _ = _system(rng, n, kmax)
    b = rng.normal(size=n)
    _, report, history = gmres_dense(lib, a, b, np.zeros(n), kmax, tol)
    bnorm = float(np.linalg.norm(f64(np.asarray(b, dtype=lib.np_dtype))))
    m = report.iterations
    assert m == kmax or report.residual <= tol * bnorm
    assert np.all(f64(history[1:m]) > tol * bnorm)  # it did not stop later than it should
    assert np.all(history[m:] == history[m])


def test_gmres_rejects_bad_arguments(lib: Native, sizes: dict[str, int]) -> None:
    """Sizes out of range give INVALID_ARGUMENT, a NaN in the matrix NON_FINITE; x untouched."""
    kmax_max, dim_max = sizes["KMAX_MAX"], sizes["GMRES_DIM_MAX"]
    x, report, _ = gmres_dense(lib, np.eye(3), np.ones(3), np.zeros(3), 2)
    assert report.status == "ok" and np.allclose(x, 1.0, rtol=16 * lib.eps, atol=0)

    def status(n: int, kmax: int, matrix: np.ndarray) -> tuple[str, np.ndarray]:
        x0 = lib.reals(np.full(max(n, 1), 0.5))
        code = lib.status("auvmpc_gmres_solve_dense", lib.ffi.new("auvmpc_gmres_workspace *"),
                          n, lib.reals(matrix), lib.reals(np.ones(n)), x0, kmax, 0.0,
                          lib.ffi.NULL, lib.ffi.NULL)
        return lib.status_name(code), lib.to_numpy(x0)

    nan_matrix = np.eye(3)
    nan_matrix[1, 2] = np.nan
    for n, kmax, matrix, expected in ((dim_max + 1, 1, np.eye(dim_max + 1), "invalid_argument"),
                                      (0, 1, np.eye(1), "invalid_argument"),
                                      (3, 0, np.eye(3), "invalid_argument"),
                                      (3, kmax_max + 1, np.eye(3), "invalid_argument"),
                                      (3, 2, nan_matrix, "non_finite")):
        got, x = status(n, kmax, matrix)
        assert got == expected
        assert np.all(x == 0.5)


def test_settings_edit_as_dict_or_struct(lib: Native, model: Model) -> None:
    """The wrapper's two ways of editing settings reach the C solver."""
    solver = Solver(lib, model, {"kmax": 5, "weights": {"dummy": [1.0, 2.0, 3.0]}}, "paper")
    assert solver.ptr.settings.kmax == 5 and solver.weights()["dummy"] == [1.0, 2.0, 3.0]
    solver.settings.horizon_steps = 20
    solver.init()
    assert solver.steps == 20 and solver.solution()[0].shape == (20, NU)
    with pytest.raises(KeyError):
        Solver(lib, model, {"no_such_field": 1})


def test_saturation_bits_are_the_headers() -> None:
    source = paths.source_dir()
    if source is None:
        pytest.skip("not in a checkout")
    header = (source / "include" / "auvmpc" / "cgmres.h").read_text()
    found = [int(m) for m in
             (re.search(rf"#define AUVMPC_CGMRES_SATURATED_{name} (\d+)", header).group(1)
              for name in ("FT", "D2", "D4"))]
    assert tuple(found) == SATURATED_BITS


# ---- bad input ---------------------------------------------------------------------------------

SENTINEL_BYTE = 0x5A
BAD_VALUES = [math.nan, math.inf, -math.inf, 1.0e300]


def solver_bytes(solver: Solver) -> bytes:
    return bytes(solver.native.ffi.buffer(solver.ptr))


@settings(max_examples=EXAMPLES)
@given(case=states, speed=_floats(1.2, 2.0), where=st.integers(0, NX + 3),
       bad=st.sampled_from(BAD_VALUES),
       function=st.sampled_from(["start", "update", "optimality", "cost", "product"]))
def test_non_finite_arguments_change_nothing(lib: Native, model: Model, case: tuple[float, ...],
                                             speed: float, where: int, bad: float,
                                             function: str) -> None:
    """A NaN, an infinity or an absurd magnitude (beyond AUVMPC_BIG, or inf once rounded to
    float) in the time, the state or the reference is refused with NON_FINITE; the solver and
    the output are left bit for bit as they were."""
    ffi = lib.ffi
    solver = Solver(lib, model, preset="paper")
    x, ref = point(model, case, speed, 0.0)
    assert solver.start(0.0, x, ref).status == "ok"
    solver.update(0.1, x, ref)
    t, ref = 0.2, list(ref)
    if where < NX:
        x[where] = bad
    elif where < NX + 3:
        ref[where - NX] = bad
    else:
        t = bad
    before = solver_bytes(solver)
    args: list[Any] = [solver.ptr, t, None, solver._ref(ref)]
    state_at = 2
    if function in ("optimality", "cost", "product"):
        args.insert(1, solver.work)  # the inspection calls' scratch
        state_at = 3
    out = None
    if function in ("start", "update"):
        out = ffi.new("auvmpc_cgmres_output *")
        ffi.memmove(out, bytes([SENTINEL_BYTE]) * ffi.sizeof(out[0]), ffi.sizeof(out[0]))
        args.append(out)
    elif function == "optimality":
        out = lib.reals(np.full(9 * solver.steps, -7777.25))
        args += [out, ffi.new("auvmpc_real *")]
    elif function == "cost":
        out = ffi.new("auvmpc_real *", -7777.25)
        args.append(out)
    else:
        out = lib.reals(np.full(NU * solver.steps, -7777.25))
        args += [lib.reals(np.ones(NU * solver.steps)), out]
    sentinel = bytes(ffi.buffer(out))
    with np.errstate(over="ignore"):  # 1e300 rounds to inf in float: still non-finite
        state = lib.reals(x, NX)
    args[state_at] = state
    status = lib.status_name(lib.status(f"auvmpc_cgmres_{function}", *args))
    assert status == "non_finite"
    assert solver_bytes(solver) == before
    assert bytes(ffi.buffer(out)) == sentinel


def test_product_rejects_non_finite_direction(lib: Native, model: Model) -> None:
    solver = Solver(lib, model, preset="paper")
    x, ref = point(model, (0.3, 20.0, 1.8, 0.0, 0.0), 1.8, 0.0)
    solver.start(0.0, x, ref)
    before = solver_bytes(solver)
    v = np.ones(NU * solver.steps)
    v[7] = math.nan
    out = lib.reals(np.full(v.size, -7777.25))
    status = lib.status("auvmpc_cgmres_product", solver.ptr, solver.work, 0.0, lib.reals(x, NX),
                        solver._ref(ref), lib.reals(v), out)
    assert lib.status_name(status) == "non_finite"
    assert solver_bytes(solver) == before
    assert np.all(lib.to_numpy(out) == -7777.25)


def _bad_settings(lib: Native, n_max: int, kmax_max: int) -> st.SearchStrategy[dict[str, Any]]:
    """One setting out of its domain (cgmres.h field comments), everything else the preset."""
    dt = 0.1  # the preset's sampling time
    weight_names = [("terminal", 3), ("stage", 3), ("rudder", 2), ("rudder_rate", 2)]

    def negative_weight(choice: tuple[int, int, float]) -> dict[str, Any]:
        which, index, value = choice
        if which == len(weight_names):
            return {"weights": {"thrust": -value}}
        name, count = weight_names[which]
        base = settings_struct(lib, None, "paper").weights
        values = list(getattr(base, name))
        values[index % count] = -value
        return {"weights": {name: values}}

    def dummy(choice: tuple[int, float]) -> dict[str, Any]:
        index, value = choice
        values = [10.0, 10.0, 10.0]
        values[index] = value
        return {"weights": {"dummy": values}}

    return st.one_of(
        _floats(2.0, 1000.0).map(lambda k: {"zeta": k / dt}),            # zeta dt >= 2
        _floats(-100.0, 0.0).map(lambda z: {"zeta": z}),                 # zeta dt <= 0
        st.integers(n_max + 1, n_max + 1000).map(lambda n: {"horizon_steps": n}),
        st.integers(-5, 0).map(lambda n: {"horizon_steps": n}),
        st.integers(-5, 0).map(lambda k: {"kmax": k}),
        st.integers(kmax_max + 1, kmax_max + 100).map(lambda k: {"kmax": k}),
        st.tuples(st.integers(0, len(weight_names)), st.integers(0, 2),
                  _floats(1.0e-6, 100.0)).map(negative_weight),
        st.tuples(st.integers(0, 2), _floats(-100.0, 0.0)).map(dummy),  # r_j <= 0
        _floats(-10.0, 0.0).map(lambda t: {"horizon": t}),
        _floats(-1.0, 0.0).map(lambda t: {"sampling_time": t}),
        _floats(-1.0, -1.0e-6).map(lambda a: {"horizon_growth": a}),
        st.integers(-3, 0).map(lambda k: {"newton_iterations": k}),
        st.integers(101, 200).map(lambda k: {"newton_iterations": k}),
        st.integers(-3, 0).map(lambda k: {"newton_restarts": k}),
        _floats(-1.0, 0.0).map(lambda t: {"newton_tolerance": t}),
        _floats(-1.0, 0.0).map(lambda t: {"divergence_residual": t}),
        st.integers(-3, 0).map(lambda k: {"divergence_updates": k}),
        _floats(-1.0, -1.0e-6).map(lambda t: {"gmres_tolerance": t}),
    )


@settings(max_examples=4 * EXAMPLES)
@given(data=st.data())
def test_settings_out_of_domain_are_refused(lib: Native, model: Model, sizes: dict[str, int],
                                            data: st.DataObject) -> None:
    """validate and init return OUT_OF_DOMAIN, and init leaves the solver untouched."""
    bad = data.draw(_bad_settings(lib, sizes["N_MAX"], sizes["KMAX_MAX"]), label="bad")
    assert validate_settings(lib, bad, "paper") == "out_of_domain"
    solver = Solver(lib, model, preset="paper")
    before = solver_bytes(solver)
    status = lib.status("auvmpc_cgmres_init", solver.ptr, model.ptr,
                        settings_struct(lib, bad, "paper"))
    assert lib.status_name(status) == "out_of_domain"
    assert solver_bytes(solver) == before


@pytest.mark.parametrize("field", ["horizon", "zeta", "newton_tolerance"])
def test_non_finite_settings_are_refused(lib: Native, field: str) -> None:
    assert validate_settings(lib, {field: math.nan}, "paper") == "non_finite"


def _rule_cases(n_max: int, kmax_max: int) -> list[tuple[dict[str, Any], str, str, int,
                                                          tuple[float, float]]]:
    """(overrides, field name, rule text, index, (low, high)): one per rule of every field."""
    nan = math.nan
    return [
        ({"weights": {"terminal": [20.0, -1.0, 10.0]}}, "cgmres.weights.terminal",
         "must be >= 0", 1, (0.0, 0.0)),
        ({"weights": {"stage": [20.0, 10.0, nan]}}, "cgmres.weights.stage", "must be finite", 2,
         (0.0, 0.0)),
        ({"weights": {"thrust": -1.0}}, "cgmres.weights.thrust", "must be >= 0", -1, (0.0, 0.0)),
        ({"weights": {"rudder": [-1.0, 50.0]}}, "cgmres.weights.rudder", "must be >= 0", 0,
         (0.0, 0.0)),
        ({"weights": {"dummy": [10.0, 0.0, 10.0]}}, "cgmres.weights.dummy", "must be > 0", 1,
         (0.0, 0.0)),
        ({"weights": {"rudder_rate": [0.5, -0.5]}}, "cgmres.weights.rudder_rate",
         "must be >= 0", 1, (0.0, 0.0)),
        ({"weights": {"rudder_rate": [nan, 0.5]}}, "cgmres.weights.rudder_rate",
         "must be finite", 0, (0.0, 0.0)),
        ({"horizon": -2.5}, "cgmres.horizon", "must be > 0", -1, (0.0, 0.0)),
        ({"horizon_steps": n_max + 1}, "cgmres.horizon_steps", f"must be in [1, {n_max}]", -1,
         (1.0, float(n_max))),
        ({"sampling_time": 0.0}, "cgmres.sampling_time", "must be > 0", -1, (0.0, 0.0)),
        ({"zeta": 25.0}, "cgmres.zeta", "must be in (0, 20)", -1, (0.0, 20.0)),
        ({"horizon_growth": -0.5}, "cgmres.horizon_growth", "must be >= 0", -1, (0.0, 0.0)),
        ({"kmax": 0}, "cgmres.kmax", f"must be in [1, {kmax_max}]", -1, (1.0, float(kmax_max))),
        ({"gmres_tolerance": -1.0}, "cgmres.gmres_tolerance", "must be >= 0", -1, (0.0, 0.0)),
        ({"newton_iterations": 0}, "cgmres.newton_iterations", "must be in [1, 100]", -1,
         (1.0, 100.0)),
        ({"newton_restarts": 101}, "cgmres.newton_restarts", "must be in [1, 100]", -1,
         (1.0, 100.0)),
        ({"newton_tolerance": 0.0}, "cgmres.newton_tolerance", "must be > 0", -1, (0.0, 0.0)),
        ({"divergence_residual": -1.0}, "cgmres.divergence_residual", "must be > 0", -1,
         (0.0, 0.0)),
        ({"divergence_updates": 0}, "cgmres.divergence_updates", "must be > 0", -1, (0.0, 0.0)),
        # two faults: the first in declaration order is reported
        ({"kmax": 0, "horizon_steps": 0}, "cgmres.horizon_steps", f"must be in [1, {n_max}]", -1,
         (1.0, float(n_max))),
    ]


def test_each_settings_rule_names_its_field(lib: Native, model: Model,
                                            sizes: dict[str, int]) -> None:
    """validate reports the field, rule, component and bounds of the first refused setting;
    Solver raises SettingsError naming them; the C text tables supply the words."""
    assert settings_refusal(lib, None, "paper") is None
    for overrides, field, rule, index, bounds in _rule_cases(sizes["N_MAX"], sizes["KMAX_MAX"]):
        refusal = settings_refusal(lib, overrides, "paper")
        assert refusal is not None, overrides
        finite = rule != "must be finite"
        assert refusal.status == ("out_of_domain" if finite else "non_finite"), overrides
        assert (refusal.field, refusal.rule, refusal.index) == (field, rule, index), overrides
        assert (refusal.low, refusal.high) == pytest.approx(bounds, rel=1e-6), overrides
        with pytest.raises(SettingsError) as info:
            Solver(lib, model, overrides, preset="paper")
        assert field in str(info.value) and rule in str(info.value)
        assert info.value.refusal == refusal


def test_inspection_leaves_the_solver_bytes_unchanged(lib: Native, model: Model) -> None:
    """optimality, cost and product take a const solver: their sweeps run in the caller's work,
    and the solver's bytes are the same before and after (also at another reference)."""
    solver = Solver(lib, model, preset="paper")
    x, ref = point(model, (0.3, 20.0, 1.8, 0.0, 0.0), 1.8, 0.0)
    solver.start(0.0, x, ref)
    solver.update(0.1, x, ref)
    before = solver_bytes(solver)
    other = (1.5, ref[1] + 0.4, ref[2] - 20.0)
    for r in (ref, other):
        solver.optimality(0.2, x, r)
        solver.cost(0.2, x, r)
        solver.product(0.2, x, r, np.linspace(-1.0, 1.0, NU * solver.steps))
        assert solver_bytes(solver) == before
    # the work is scratch: a fresh one gives the same numbers
    values, norm = solver.optimality(0.2, x, other)
    solver.work = lib.ffi.new("auvmpc_cgmres_work *")
    again, norm_again = solver.optimality(0.2, x, other)
    assert norm_again == norm and np.array_equal(again, values)


def test_unchecked_models_are_refused(lib: Native, model: Model) -> None:
    """A zeroed model, and one with valid parameters copied in but never initialised, are
    refused by auvmpc_cgmres_init with NOT_INITIALIZED; the solver is untouched."""
    ffi = lib.ffi
    solver = Solver(lib, model, preset="paper")
    before = solver_bytes(solver)
    zeroed = ffi.new("auvmpc_model *")
    copied = ffi.new("auvmpc_model *")
    copied.p = model.ptr.p
    for fake in (zeroed, copied):
        status = lib.status("auvmpc_cgmres_init", solver.ptr, fake, solver.settings)
        assert lib.status_name(status) == "not_initialized"
        assert solver_bytes(solver) == before
    assert lib.status_name(lib.status("auvmpc_model_check", copied)) == "not_initialized"
    assert lib.status_name(lib.status("auvmpc_model_check", model.ptr)) == "ok"


@settings(max_examples=EXAMPLES)
@given(zdt=_floats(0.01, 1.99), steps=st.integers(1, 32), kmax=st.integers(1, 10),
       weight=_floats(0.0, 100.0), dummy=_floats(1.0e-3, 100.0))
def test_settings_inside_the_domain_are_accepted(lib: Native, sizes: dict[str, int], zdt: float,
                                                 steps: int, kmax: int, weight: float,
                                                 dummy: float) -> None:
    assume(steps <= sizes["N_MAX"] and kmax <= sizes["KMAX_MAX"])
    good = {"zeta": zdt / 0.1, "horizon_steps": steps, "kmax": kmax,
            "weights": {"rudder": [weight, weight], "dummy": [dummy, dummy, dummy]}}
    assert validate_settings(lib, good, "paper") == "ok"


# ---- the command is always inside the bounds -----------------------------------------------------

wild_states = st.tuples(_floats(-math.pi, math.pi), _floats(-0.5, 3.0), _floats(-1.0, 1.0),
                        _floats(-0.5, 0.5))
wild_references = st.tuples(_floats(0.3, 2.6), _floats(-4.0, 4.0), _floats(-400.0, 400.0))


@settings(max_examples=EXAMPLES)
@given(first=wild_states, ref=wild_references, jumps=st.lists(wild_states, min_size=1, max_size=4),
       preset=st.sampled_from(["paper", "default"]), updates=st.integers(1, 8))
def test_commands_stay_inside_the_bounds(lib: Native, model: Model, first: tuple[float, ...],
                                         ref: tuple[float, float, float],
                                         jumps: list[tuple[float, ...]], preset: str,
                                         updates: int) -> None:
    """From any state, for any reference (thrust beyond the bounds included), and through
    jumps of the measured state, every command start and update return is inside the
    bounds, and a saturation flag is set only on a command that sits on the bound it was
    clamped to."""
    lo, hi = (np.asarray(b, dtype=lib.np_dtype) for b in model.input_bounds)
    solver = Solver(lib, model, preset=preset)
    bits = SATURATED_BITS
    allowed = {"ok", "not_converged", "saturated", "recovered", "diverged"}
    t = 0.0
    out = solver.start(t, [0.0, 0.0, *first], ref)
    outputs = [out]
    for state in jumps:
        x = np.array([0.0, 0.0, *state])
        for _ in range(updates):
            t += solver.ptr.settings.sampling_time
            outputs.append(solver.update(t, x, ref))
            x = model.rk4_step(x, outputs[-1].inputs, float(solver.ptr.settings.sampling_time))
    for out in outputs:
        assert out.status in allowed
        assert np.all(out.inputs >= lo) and np.all(out.inputs <= hi), out
        for j in range(NU):
            if out.saturated & bits[j]:
                assert out.inputs[j] in (lo[j], hi[j])
