"""C/GMRES against an independent optimizer: the discretised optimal control problem of
cgmres.h written out in CasADi from data/PARAMETERS.md and solved by IPOPT.

Nothing of the C library enters the CasADi problem except the stored vehicle coefficients (the
input data, read back as the library holds them so both solvers see the same numbers): the
kinetics, the Euler prediction, the objective and the bound equalities of Eq. 9 are written
here from the documentation. IPOPT solves the problem with the raw inputs and raw dummies as
decision variables; C/GMRES solves it by Newton-GMRES at start-up (auvmpc_cgmres_start,
which converges in this whole domain: it must return "ok", nothing is repeated).

Agreement is judged in the normalised metric of cgmres.h, where the condensed Jacobian A of
the C solver is well conditioned: both solutions are within kappa ||rhs|| of the exact optimum
(first order, kappa = ||A^-1||, rhs the condensed Newton right-hand side of
csrc/cgmres_ocp.c), so their difference is bounded by kappa (||rhs(C)|| + ||rhs(IPOPT)||) plus the rounding of the
library's real type. The bound is computed from the residuals each solver actually left, and
the IPOPT point is separately required to satisfy the C library's optimality conditions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

casadi = pytest.importorskip("casadi")

from pyharness import Model, Native  # noqa: E402
from pyharness.model import NU  # noqa: E402
from pyharness.solver import Solver  # noqa: E402

# The paper preset as cgmres.h documents it (AUVMPC_PRESET_PAPER): S_f = Q = diag(20, 10, 10),
# R = diag(50, 50), R_FT = 50, r = 10 on every dummy, T = 2.5 s, N = 25.
PAPER = {"terminal": [20.0, 10.0, 10.0], "stage": [20.0, 10.0, 10.0], "thrust": 50.0,
         "rudder": [50.0, 50.0], "dummy": [10.0, 10.0, 10.0], "rudder_rate": [0.0, 0.0]}
# The rudder rate term 1/2 R_rate ((d_i - d_i-1) / dt)^2 (cgmres.h) at nonzero weights, the
# first stage against the previous command (solution.last_inputs): the problem it makes is
# checked against IPOPT with the same tolerances as the paper's.
RATE_WEIGHTS = ((0.3, 0.3), (1.0, 2.0))
HORIZON, STEPS = 2.5, 25
IPOPT_OPTIONS = {"ipopt.tol": 1.0e-10, "ipopt.acceptable_iter": 0, "ipopt.print_level": 0,
                 "ipopt.sb": "yes", "ipopt.max_iter": 500, "print_time": False}
EXAMPLES = 25


# ---- the problem, written from the documentation -----------------------------------------------

def kinetics(p: dict[str, float], nu: Any, inputs: Any) -> Any:
    """nu_dot = M^-1 (tau - C_RB nu - C_A nu - D nu - D_q) of data/PARAMETERS.md, no current;
    D_q with the cross-flow drag (Y_vv |v| v + Y_rr |r| r in sway, N_vv |v| v + N_rr |r| r
    in yaw), tau with the speed-proportional lift of model.h (Y_uv u v + Y_ur u r in sway,
    N_uv u v + N_ur u r in yaw); both zero for the C-AUV#4 surrogate."""
    ca = casadi
    u, v, r = nu[0], nu[1], nu[2]
    f_t, d2, d4 = inputs[0], inputs[1], inputs[2]
    m = p["m"]
    mass = ca.DM([[m - p["X_udot"], 0.0, 0.0],
                  [0.0, m - p["Y_vdot"], -p["Y_rdot"]],
                  [0.0, -p["N_vdot"], p["Iz"] - p["N_rdot"]]])
    c_rb = ca.vertcat(-m * r * v, m * r * u, 0.0)
    c_a = ca.vertcat((p["Y_vdot"] * v + p["Y_rdot"] * r) * r,
                     -p["X_udot"] * u * r,
                     (-p["Y_vdot"] * v - p["Y_rdot"] * r) * u + p["X_udot"] * u * v)
    damping = -ca.vertcat(p["X_u"] * u, p["Y_v"] * v + p["Y_r"] * r, p["N_v"] * v + p["N_r"] * r)
    vv, rr = ca.fabs(v) * v, ca.fabs(r) * r
    quadratic = ca.vertcat(p["D_quad"] * ca.tanh(10.0 * u) * u**2,
                           -p["Y_vv"] * vv - p["Y_rr"] * rr, -p["N_vv"] * vv - p["N_rr"] * rr)
    uf2 = u**2 + v**2
    beta = ca.atan(v / ca.sqrt(uf2))
    q = 0.5 * p["rho"] * p["C_L"] * uf2
    tau = ca.vertcat(f_t, q * ((d4 - d2) - 2.0 * beta), q * p["l_delta"] * ((d2 - d4) + 2.0 * beta))
    lift = ca.vertcat(0.0, (p["Y_uv"] * v + p["Y_ur"] * r) * u, (p["N_uv"] * v + p["N_ur"] * r) * u)
    return ca.solve(mass, tau + lift - c_rb - c_a - damping - quadratic)


@dataclass
class Oracle:
    """IPOPT on the discretised problem; parameters [e0, u0, v0, r0, u_d, F_Tn, d2_-1, d4_-1]
    (the previous rudders count only with a rate weight)."""

    solver: Any
    kkt: Any          # (x, p, lam) -> gradient of the Lagrangian and the constraints
    objective: Any    # (x, p) -> J
    dummies: bool
    centre: np.ndarray
    half: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    def solve(self, z0: np.ndarray, ref: tuple[float, float, float],
              previous: tuple[float, float] = (0.0, 0.0)) -> dict[str, Any]:
        n = STEPS
        param = np.array([*z0, ref[0], ref[2], *previous])
        # Start as C/GMRES does: thrust at the reference, rudders centred, dummies off zero.
        guess = np.tile([np.clip(ref[2], 0.95 * self.lo[0], 0.95 * self.hi[0]), 0.0, 0.0], n)
        if self.dummies:
            gap = self.half**2 - (guess.reshape(n, NU) - self.centre)**2
            w0 = np.sqrt(np.maximum(gap, (0.1 * self.half)**2)).ravel()
            res = self.solver(x0=np.concatenate([guess, w0]), p=param, lbg=0.0, ubg=0.0)
        else:
            res = self.solver(x0=guess, p=param, lbx=np.tile(self.lo, n), ubx=np.tile(self.hi, n))
        x = np.array(res["x"]).ravel()
        out = {"x": x, "J": float(res["f"]), "status": self.solver.stats()["return_status"],
               "inputs": x[:NU * n].reshape(n, NU)}
        if self.dummies:
            lam = np.array(res["lam_g"]).ravel()
            out["dummies"] = x[NU * n:].reshape(n, NU)
            out["lam"] = lam
            grad, g = self.kkt(x, param, lam)
            out["grad"], out["g"] = np.array(grad).ravel(), np.array(g).ravel()
        return out


_ORACLES: dict[tuple[Any, ...], Oracle] = {}
# the cross-flow and lift coefficients, which make a different problem per set
ADDED_TERM_NAMES = ("Y_vv", "Y_rr", "N_vv", "N_rr", "Y_uv", "Y_ur", "N_uv", "N_ur")


def vehicle(model: Model) -> dict[str, float]:
    """The coefficients as the library holds them (rounded to its real type)."""
    p = model.ptr.p
    return {name: float(getattr(p, name)) for name, _ in model.native.ffi.typeof(p).fields}


def oracle(model: Model, dummies: bool, rate: tuple[float, float] = (0.0, 0.0)) -> Oracle:
    p = vehicle(model)
    key = (model.native.real, dummies, tuple(rate), tuple(p[k] for k in ADDED_TERM_NAMES))
    if key in _ORACLES:
        return _ORACLES[key]
    ca = casadi
    assert p["xg"] == 0.0, "the Coriolis forms of PARAMETERS.md are written for x_g = 0"
    lo, hi = (np.asarray(b, dtype=np.float64) for b in model.input_bounds)
    centre, half = 0.5 * (hi + lo), 0.5 * (hi - lo)
    n, dt = STEPS, HORIZON / STEPS
    u_var = ca.SX.sym("u", NU * n)
    w_var = ca.SX.sym("w", NU * n)
    par = ca.SX.sym("p", 8)
    u_d, f_n = par[4], par[5]
    q, s_f = PAPER["stage"], PAPER["terminal"]
    r_in = [PAPER["thrust"], *PAPER["rudder"]]
    z = par[0:4]  # [psi - psi_d, u, v, r]
    previous = par[6:8]  # the rudders of the command before the horizon
    cost, cons = 0.0, []

    def tracking(weights: list[float], z: Any) -> Any:
        e = [z[1] - u_d, z[2], z[0]]
        return 0.5 * sum(weights[k] * e[k]**2 for k in range(3))

    for i in range(n):
        ui = u_var[NU * i:NU * (i + 1)]
        stage = tracking(q, z) + 0.5 * (r_in[0] * (ui[0] - f_n)**2 + r_in[1] * ui[1]**2 +
                                        r_in[2] * ui[2]**2)
        if any(rate):
            stage += sum(0.5 * rate[j] * ((ui[1 + j] - previous[j]) / dt)**2 for j in range(2))
        previous = ui[1:3]
        if dummies:
            wi = w_var[NU * i:NU * (i + 1)]
            stage -= sum(PAPER["dummy"][j] * wi[j] for j in range(NU))
            # Eq. 9, divided by h_j^2 (an equation scaling: the same feasible set).
            cons += [((ui[j] - centre[j])**2 + wi[j]**2 - half[j]**2) / half[j]**2
                     for j in range(NU)]
        cost += dt * stage
        nu_dot = kinetics(p, z[1:4], ui)
        z = ca.vertcat(z[0] + dt * z[3], z[1:4] + dt * nu_dot)
    cost += tracking(s_f, z)
    x = ca.vertcat(u_var, w_var) if dummies else u_var
    nlp = {"x": x, "f": cost, "p": par}
    if dummies:
        g = ca.vertcat(*cons)
        nlp["g"] = g
        lam = ca.SX.sym("lam", g.shape[0])
        lagrangian = cost + ca.dot(lam, g)
        kkt = ca.Function("kkt", [x, par, lam], [ca.gradient(lagrangian, x), g])
    else:
        kkt = None
    solver = ca.nlpsol(f"oracle_{'dummy' if dummies else 'box'}_{len(_ORACLES)}", "ipopt", nlp,
                       IPOPT_OPTIONS)
    objective = ca.Function("J", [x, par], [cost])
    _ORACLES[key] = Oracle(solver, kkt, objective, dummies, centre, half, lo, hi)
    return _ORACLES[key]


# ---- comparison ---------------------------------------------------------------------------------

def wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def reduced_state(lib: Native, x: np.ndarray, ref: tuple[float, float, float]) -> np.ndarray:
    """[wrap(psi - psi_d), u, v, r] from the state as the library receives it (rounded)."""
    xr = np.asarray(x, dtype=lib.np_dtype).astype(np.float64)
    heading = float(np.asarray(ref[1], dtype=lib.np_dtype))
    return np.array([wrap(xr[2] - heading), xr[3], xr[4], xr[5]])


def f64(a: Any) -> np.ndarray:
    return np.asarray(a, dtype=np.float64)


@dataclass
class Point:
    """A solution as the C library sees it: normalised unknowns, F and the condensed residual."""

    uh: np.ndarray
    wh: np.ndarray
    mt: np.ndarray
    F: np.ndarray
    rhs: np.ndarray
    cost: float


def examine(solver: Solver, x: np.ndarray, ref: tuple[float, float, float]) -> Point:
    uh, wh, mt = solver.normalised()
    values, _ = solver.optimality(0.0, x, ref)
    return Point(uh, wh, mt, f64(values), solver.newton_rhs(0.0, x, ref),
                 solver.cost(0.0, x, ref))


def noise_of_f(lib: Native, n: int) -> float:
    """Rounding of ||F||: each of the 9N rows carries about 8 sqrt(N) eps (N-step sweeps of
    order-one normalised terms, rounding errors growing like sqrt(N)), so 8 sqrt(N) sqrt(9N)
    eps for the norm."""
    return 8.0 * math.sqrt(n) * math.sqrt(9.0 * n) * lib.eps


def cost_noise(lib: Native, n: int, cost: float, dummy_part: float) -> float:
    """Rounding of the discretised cost: recursive summation of N + 1 terms of ~10 roundings
    each, (N + 11) eps sum |terms|, sum |terms| = |J| + 2 (dummy part)."""
    return (n + 11) * lib.eps * (abs(cost) + 2.0 * dummy_part)


def compare(lib: Native, model: Model, x: np.ndarray, ref: tuple[float, float, float],
            rate: tuple[float, float] = (0.0, 0.0),
            previous: tuple[float, float] = (0.0, 0.0)) -> dict[str, float]:
    """Solves one case with both solvers, asserts their agreement and returns the figures.
    @p rate: the rudder rate weights; @p previous: the rudders of the previous command."""
    overrides = {"weights": {"rudder_rate": list(rate)}}
    solver = Solver(lib, model, overrides, preset="paper")
    n, dt = solver.steps, solver.dt
    solver.previous_command = [ref[2], *previous]
    # the previous rudders as the library holds them (rounded to its real type)
    previous = tuple(float(v) for v in solver.previous_command[1:])
    out = solver.start(0.0, x, ref)
    assert out.status == "ok", out
    c_point = examine(solver, x, ref)
    a_mat = solver.condensed_matrix(0.0, x, ref)
    sv = np.linalg.svd(a_mat, compute_uv=False)
    kappa, a_norm = 1.0 / sv[-1], sv[0]

    ipopt = oracle(model, dummies=True, rate=rate).solve(reduced_state(lib, x, ref), ref,
                                                         previous)
    assert ipopt["status"] == "Solve_Succeeded", ipopt["status"]
    h, c = solver.half_range, solver.centre
    r = np.array(solver.weights()["dummy"])
    s = solver.row_scale
    lo, hi = model.input_bounds
    assert np.all(ipopt["inputs"] > lo) and np.all(ipopt["inputs"] < hi)
    assert np.all(ipopt["dummies"] > 0.0)

    # The IPOPT point in the C library: its multipliers are dt mu h^2 (the constraint of the
    # CasADi problem is divided by h^2 and the cost carries dt).
    lam = ipopt["lam"].reshape(n, NU)
    at_ipopt = Solver(lib, model, overrides, preset="paper")
    at_ipopt.previous_command = [ref[2], *previous]
    at_ipopt.set_solution(ipopt["inputs"], ipopt["dummies"], lam / (dt * h**2))
    i_point = examine(at_ipopt, x, ref)

    # (1) The IPOPT point satisfies the C library's optimality conditions: its F is IPOPT's own
    # KKT residual (computed exactly by CasADi, expressed in the rows of F: stationarity / (dt
    # s_j / h_j), dummy rows / (dt r_j), constraints as they are) plus the library's rounding.
    grad = ipopt["grad"]
    kkt_rows = np.hstack([grad[:NU * n].reshape(n, NU) / (dt * s / h),
                          grad[NU * n:].reshape(n, NU) / (dt * r),
                          ipopt["g"].reshape(n, NU)])
    noise = noise_of_f(lib, n)
    assert np.linalg.norm(i_point.F) <= np.linalg.norm(kkt_rows) + noise, (
        np.linalg.norm(i_point.F), np.linalg.norm(kkt_rows), noise)

    # (2) The solutions: both within kappa ||rhs|| of the optimum (first order; factor 2 for the
    # second-order terms), the rhs of each carrying the rounding of F amplified by the
    # condensation factors 1 + a |uh| / wh + a |uh| mt / wh^2.
    a = solver.barrier
    amplification = float(np.max(1.0 + a * np.abs(c_point.uh) / c_point.wh +
                                 a * np.abs(c_point.uh) * c_point.mt / c_point.wh**2))
    residuals = np.linalg.norm(c_point.rhs) + np.linalg.norm(i_point.rhs)
    distance = 2.0 * kappa * (residuals + 2.0 * amplification * noise)
    du = np.abs(c_point.uh - i_point.uh)
    assert np.max(du) <= distance, (np.max(du, axis=0), distance)
    assert np.all(np.abs(c_point.uh) < 1.0)
    assert np.all(out.inputs >= lo) and np.all(out.inputs <= hi)

    # (3) The objective. CasADi's J and the library's J at the same (IPOPT) point are the same
    # function: equal up to the rounding of the library's cost.
    dummy_part = dt * float(np.sum(r * ipopt["dummies"]))
    j_noise = cost_noise(lib, n, ipopt["J"], dummy_part)
    assert abs(i_point.cost - ipopt["J"]) <= j_noise + 64 * np.finfo(float).eps * abs(ipopt["J"])
    # The optimal costs: with x* the optimum and lambda* its multipliers,
    #   J(x) - J(x*) = L(x) - L(x*) - lambda*^T g(x) = O(|x - x*|^2) - lambda*^T g(x),
    # lambda*^T g = dt sum r h mt Fc in the rows of F; the Hessian of L in normalised units is
    # about dt s A, over (uh, wh) whose deviations are at most (1 + |uh| / wh) those of uh.
    constraint = dt * float(np.sum(r * h * c_point.mt * (np.abs(c_point.F[:, 2 * NU:]) +
                                                         np.abs(i_point.F[:, 2 * NU:]))))
    spread = float(np.max(1.0 + np.abs(c_point.uh) / c_point.wh))
    curvature = 0.5 * dt * float(np.max(s)) * a_norm * (spread * distance)**2 * 2.0
    c_noise = cost_noise(lib, n, c_point.cost, dt * float(np.sum(r * h * c_point.wh)))
    cost_tol = constraint + curvature + c_noise + j_noise
    assert abs(c_point.cost - ipopt["J"]) <= cost_tol, (c_point.cost, ipopt["J"], cost_tol)

    first_c = c.astype(float) + h * c_point.uh[0]
    first_i = ipopt["inputs"][0]
    return {"thrust_N": abs(first_c[0] - first_i[0]),
            "rudder_deg": float(np.max(np.degrees(np.abs(first_c[1:] - first_i[1:])))),
            "cost": abs(c_point.cost - ipopt["J"]), "cost_ratio": abs(c_point.cost - ipopt["J"]) /
            cost_tol, "max_duh": float(np.max(du)), "duh_ratio": float(np.max(du)) / distance,
            "kappa": kappa}


FIGURES: list[dict[str, float]] = []


@pytest.fixture(scope="module", autouse=True)
def report_figures(lib: Native):
    """Prints the largest differences measured (pytest -s shows them)."""
    FIGURES.clear()
    yield
    if FIGURES:
        worst = {k: max(f[k] for f in FIGURES) for k in FIGURES[0]}
        print(f"\n[{lib.real}] C/GMRES vs IPOPT over {len(FIGURES)} cases: "
              + ", ".join(f"{k} {v:.3g}" for k, v in worst.items()))


def test_preset_is_the_documented_paper_preset(lib: Native, model: Model) -> None:
    solver = Solver(lib, model, preset="paper")
    assert solver.weights() == PAPER
    assert solver.steps == STEPS and float(solver.ptr.settings.horizon) == HORIZON


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


@settings(max_examples=EXAMPLES)
@given(u=_floats(1.2, 2.2), v=_floats(-0.2, 0.2), r=_floats(-0.1, 0.1),
       error_deg=_floats(-60.0, 60.0), psi_d=_floats(-math.pi, math.pi),
       u_d=_floats(1.2, 2.0), offset=_floats(-20.0, 20.0))
def test_cgmres_agrees_with_ipopt(lib: Native, model: Model, u: float, v: float, r: float,
                                  error_deg: float, psi_d: float, u_d: float,
                                  offset: float) -> None:
    x = np.array([0.0, 0.0, psi_d + math.radians(error_deg), u, v, r])
    ref = (u_d, psi_d, model.thrust_for_surge_speed(u_d) + offset)
    FIGURES.append(compare(lib, model, x, ref))


@settings(max_examples=EXAMPLES)
@given(u=_floats(1.2, 2.2), v=_floats(-0.2, 0.2), r=_floats(-0.1, 0.1),
       error_deg=_floats(-60.0, 60.0), psi_d=_floats(-math.pi, math.pi),
       u_d=_floats(1.2, 2.0), offset=_floats(-20.0, 20.0),
       previous_deg=st.tuples(_floats(-20.0, 20.0), _floats(-20.0, 20.0)),
       rate=st.sampled_from(RATE_WEIGHTS))
def test_cgmres_agrees_with_ipopt_with_rudder_rate(lib: Native, model: Model, u: float,
                                                   v: float, r: float, error_deg: float,
                                                   psi_d: float, u_d: float, offset: float,
                                                   previous_deg: tuple[float, float],
                                                   rate: tuple[float, float]) -> None:
    """The problem with the rudder rate term: the same agreement, the previous command
    anywhere within 20 deg (IPOPT's first-stage rate term uses it as a parameter)."""
    x = np.array([0.0, 0.0, psi_d + math.radians(error_deg), u, v, r])
    ref = (u_d, psi_d, model.thrust_for_surge_speed(u_d) + offset)
    previous = (math.radians(previous_deg[0]), math.radians(previous_deg[1]))
    FIGURES.append(compare(lib, model, x, ref, rate, previous))


@settings(max_examples=EXAMPLES // 2)
@example(u=1.8, v=0.0, r=0.0, error_deg=45.0, psi_d=0.0, u_d=1.8, offset=0.0)  # from v = r = 0
@given(u=_floats(1.2, 2.2), v=_floats(-0.3, 0.3), r=_floats(-0.15, 0.15),
       error_deg=_floats(-60.0, 60.0), psi_d=_floats(-math.pi, math.pi),
       u_d=_floats(1.2, 2.0), offset=_floats(-20.0, 20.0))
def test_cgmres_agrees_with_ipopt_with_cross_flow(lib: Native, cross_flow_model: Model, u: float,
                                                  v: float, r: float, error_deg: float,
                                                  psi_d: float, u_d: float,
                                                  offset: float) -> None:
    """The C-AUV#4 with cross-flow drag (pyharness.testing.CROSS_FLOW): the same agreement.
    Turns from up to 60 deg off the reference cross v = 0 and r = 0 along the horizon, where
    |v| v is C^1 only, which is all the optimality conditions (and IPOPT) need."""
    x = np.array([0.0, 0.0, psi_d + math.radians(error_deg), u, v, r])
    ref = (u_d, psi_d, cross_flow_model.thrust_for_surge_speed(u_d) + offset)
    FIGURES.append(compare(lib, cross_flow_model, x, ref))


@settings(max_examples=EXAMPLES // 2)
@example(u=1.8, v=0.0, r=0.0, error_deg=45.0, psi_d=0.0, u_d=1.8, offset=0.0)  # from v = r = 0
@given(u=_floats(1.2, 2.2), v=_floats(-0.3, 0.3), r=_floats(-0.15, 0.15),
       error_deg=_floats(-60.0, 60.0), psi_d=_floats(-math.pi, math.pi),
       u_d=_floats(1.2, 2.0), offset=_floats(-20.0, 20.0))
def test_cgmres_agrees_with_ipopt_with_lift(lib: Native, lift_model: Model, u: float, v: float,
                                            r: float, error_deg: float, psi_d: float,
                                            u_d: float, offset: float) -> None:
    """The C-AUV#4 with cross-flow drag and speed-proportional lift (pyharness.testing.CROSS_FLOW
    and LIFT: Y_uv -300, Y_ur 200, N_uv 150, N_ur -600, the size of its linear terms at
    1.8 m/s): the same agreement, with the lift's u column in the costates."""
    x = np.array([0.0, 0.0, psi_d + math.radians(error_deg), u, v, r])
    ref = (u_d, psi_d, lift_model.thrust_for_surge_speed(u_d) + offset)
    FIGURES.append(compare(lib, lift_model, x, ref))


def test_rate_term_holds_the_first_rudder_near_the_previous_command(lib: Native,
                                                                    model: Model) -> None:
    """A 30 deg heading error with the rudders at rest: the rate weight (R_rate 1 on both)
    makes the first command smaller than without it, in C/GMRES and IPOPT alike."""
    x = np.array([0.0, 0.0, math.radians(30.0), 1.8, 0.0, 0.0])
    ref = (1.8, 0.0, model.thrust_for_surge_speed(1.8))
    firsts = []
    for rate in ((0.0, 0.0), (1.0, 1.0)):
        compare(lib, model, x, ref, rate, (0.0, 0.0))
        solver = Solver(lib, model, {"weights": {"rudder_rate": list(rate)}}, preset="paper")
        solver.previous_command = [ref[2], 0.0, 0.0]
        firsts.append(np.abs(solver.start(0.0, x, ref).inputs[1:]))
    assert np.all(firsts[1] < firsts[0]), firsts


def test_dummies_command_less_rudder_than_hard_bounds(lib: Native, model: Model) -> None:
    """The remark of the issue: with r = 10 on the rudders, the first rudder command for a
    30 deg heading error is about 3.6 deg against 5.9 deg with hard bounds (a related study).

    Here (surrogate vehicle, paper weights, cruise at 1.8 m/s) C/GMRES and IPOPT with dummies
    command 3.66 deg and IPOPT with box bounds 6.08 deg. The reason is structural: near the
    centre the dummy term -r w = -r sqrt(h^2 - d^2) ~ -r h + r d^2 / (2 h) adds r / h = 38 to
    the rudder weight R = 50, a stiffer penalty than hard bounds that are not active. Only the
    ordering (and that the hard bounds are not active) is asserted; the figures are printed."""
    x = np.array([0.0, 0.0, math.radians(30.0), 1.8, 0.0, 0.0])
    ref = (1.8, 0.0, model.thrust_for_surge_speed(1.8))
    figures = compare(lib, model, x, ref)
    solver = Solver(lib, model, preset="paper")
    first = solver.start(0.0, x, ref).inputs
    box = oracle(model, dummies=False).solve(reduced_state(lib, x, ref), ref)
    assert box["status"] == "Solve_Succeeded"
    dummy = oracle(model, dummies=True).solve(reduced_state(lib, x, ref), ref)
    lo, hi = model.input_bounds
    hard = box["inputs"][0]
    assert np.all(np.abs(hard[1:]) < hi[1:] - 1.0e-6)  # the bounds are not active
    # A 30 deg error to starboard of the reference: turn to port, d2 < 0 < d4 (PARAMETERS.md).
    assert first[1] < 0.0 < first[2] and hard[1] < 0.0 < hard[2]
    assert abs(float(first[1])) < abs(hard[1]) and abs(float(first[2])) < abs(hard[2])
    print(f"\n[{lib.real}] 30 deg heading error, first rudder d2: C/GMRES "
          f"{math.degrees(float(first[1])):.3f} deg, IPOPT with dummies "
          f"{math.degrees(dummy['inputs'][0][1]):.3f} deg, IPOPT with hard bounds "
          f"{math.degrees(hard[1]):.3f} deg; C vs IPOPT {figures['rudder_deg']:.2g} deg")
