"""Reference values of tests/c/test_model.c's cross-flow case (test_cross_flow_reference) and
of its cross-flow plus lift case (test_lift_reference),
computed independently of the C code: the kinetics of include/auvmpc/model.h written in
Fossen's matrix form (C_RB and C_A as matrices, M solved by LU, not the library's collected
coefficients), in 40-digit arithmetic (mpmath), for the C-AUV#4 surrogate of
data/c_auv4_surrogate.json with the cross-flow coefficients below, and the lift coefficients
too for the second case (of the size of the surrogate's linear terms at 1.8 m/s: Y_v -682,
N_v 266, Y_r 542, N_r -1310 against Y_uv u -540, N_uv u 270, Y_ur u 360, N_ur u -1080).

Run by hand (python3 tests/c/model_reference.py, with mpmath installed); it prints the C
initializers that test_model.c holds. Not part of the suite: the numbers are data.
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath as mp

mp.mp.dps = 40
CROSS_FLOW = {"Y_vv": -200.0, "Y_rr": 2.0, "N_vv": -5.0, "N_rr": -30.0}
LIFT = {"Y_uv": -300.0, "Y_ur": 200.0, "N_uv": 150.0, "N_ur": -600.0}
NO_LIFT = {name: 0.0 for name in LIFT}
# [x, y, psi, u, v, r] over ground, [F_T, delta2, delta4], current (speed, direction)
STATE = [12.0, -7.5, 0.3, 1.6, -0.25, 0.12]
INPUTS = [110.0, 0.1, -0.05]
CURRENT = (0.4, 1.0)


def params(lift: dict[str, float]) -> dict[str, mp.mpf]:
    path = Path(__file__).resolve().parents[2] / "data" / "c_auv4_surrogate.json"
    doc = json.loads(path.read_text())
    out = {k: mp.mpf(v) for k, v in doc.items() if isinstance(v, (int, float))}
    out.update({k: mp.mpf(v) for k, v in CROSS_FLOW.items()})
    out.update({k: mp.mpf(v) for k, v in lift.items()})
    return out


def derivative(p: dict[str, mp.mpf], x: list[float], inputs: list[float],
               current: tuple[float, float] | None) -> list[mp.mpf]:
    """x_dot of the plant (Eqs. 1-6 with the cross-flow and lift terms of model.h)."""
    psi, u, v, r = (mp.mpf(x[i]) for i in (2, 3, 4, 5))
    ft, d2, d4 = (mp.mpf(a) for a in inputs)
    uc = vc = mp.mpf(0)
    if current is not None:
        speed, direction = mp.mpf(current[0]), mp.mpf(current[1])
        uc, vc = speed * mp.cos(direction - psi), speed * mp.sin(direction - psi)
    ur, vr = u - uc, v - vc
    m, xg = p["m"], p["xg"]
    mass = mp.matrix([[m - p["X_udot"], 0, 0],
                      [0, m - p["Y_vdot"], m * xg - p["Y_rdot"]],
                      [0, m * xg - p["N_vdot"], p["Iz"] - p["N_rdot"]]])
    c_rb = mp.matrix([[0, 0, -m * (xg * r + vr)], [0, 0, m * ur],
                      [m * (xg * r + vr), -m * ur, 0]])
    c_a = mp.matrix([[0, 0, p["Y_vdot"] * vr + p["Y_rdot"] * r], [0, 0, -p["X_udot"] * ur],
                     [-p["Y_vdot"] * vr - p["Y_rdot"] * r, p["X_udot"] * ur, 0]])
    damping = -mp.matrix([[p["X_u"], 0, 0], [0, p["Y_v"], p["Y_r"]], [0, p["N_v"], p["N_r"]]])
    quadratic = mp.matrix([p["D_quad"] * mp.tanh(10 * ur) * ur**2,
                           -p["Y_vv"] * abs(vr) * vr - p["Y_rr"] * abs(r) * r,
                           -p["N_vv"] * abs(vr) * vr - p["N_rr"] * abs(r) * r])
    uf2 = ur**2 + vr**2
    beta = mp.atan(vr / mp.sqrt(uf2))
    lift = mp.mpf("0.5") * p["rho"] * p["C_L"] * uf2 * ((d4 - d2) - 2 * beta)
    tau = mp.matrix([ft, lift, -p["l_delta"] * lift])
    # speed-proportional lift, tau_L of model.h: in the body, water-relative
    tau_l = mp.matrix([0, p["Y_uv"] * ur * vr + p["Y_ur"] * ur * r,
                       p["N_uv"] * ur * vr + p["N_ur"] * ur * r])
    nu = mp.matrix([ur, vr, r])
    nu_dot = mp.lu_solve(mass, tau + tau_l - (c_rb + c_a) * nu - damping * nu - quadratic)
    c, s = mp.cos(psi), mp.sin(psi)
    return [c * u - s * v, s * u + c * v, r,
            nu_dot[0] + r * vc, nu_dot[1] - r * uc, nu_dot[2]]


def c_array(name: str, values: list[mp.mpf]) -> str:
    body = ", ".join(mp.nstr(value, 17, min_fixed=0, max_fixed=0) for value in values)
    return f"static const double {name}[AUVMPC_NX] = {{{body}}};"


if __name__ == "__main__":
    vehicle = params(NO_LIFT)
    print("/* test_cross_flow_reference */")
    print(c_array("still_water", derivative(vehicle, STATE, INPUTS, None)))
    print(c_array("in_current", derivative(vehicle, STATE, INPUTS, CURRENT)))
    vehicle = params(LIFT)
    print("/* test_lift_reference (cross-flow and lift) */")
    print(c_array("still_water", derivative(vehicle, STATE, INPUTS, None)))
    print(c_array("in_current", derivative(vehicle, STATE, INPUTS, CURRENT)))
