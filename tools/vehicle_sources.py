"""Two published vehicles mapped onto the library's model: the tables as published, the mapping
written out step by step, and each source's own horizontal-plane equations to check the mapping
against (turning circle, speed against thrust). data/PARAMETERS.md explains every step.

    python tools/vehicle_sources.py            # writes data/remus100.json, data/nps_auv2.json
    python tools/vehicle_sources.py --check    # fails if the files differ from what it writes

REMUS 100: Prestero (2001), "Verification of a six-degree of freedom simulation model for the
REMUS autonomous underwater vehicle", MIT/WHOI MSc thesis, the coefficient table of ch. 4
(dimensional, SI, origin at the centre of buoyancy). NPS AUV II: Healey and Lienard (1993),
"Multivariable sliding mode control for autonomous diving and steering of unmanned underwater
vehicles", IEEE J. Oceanic Eng. 18(3), non-dimensional (prime system: rho/2, L) coefficients,
with the cross-flow drag strip integral as Fossen's MSS toolbox evaluates it (npsauv.m).

Only the numbers of those tables come from the sources; the equations below are written from
the library's model (include/auvmpc/model.h) and the sources' published model forms.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any, Callable

DATA = Path(__file__).resolve().parents[1] / "data"
DESIGN_SPEED = 1.5
"""m/s at which the sources' own turn is reported beside the model's (checks): the cruise
speed of both vehicles (Prestero trims REMUS at 1.51 m/s; NPS AUV II runs 1.5 m/s near
1200 rpm). The mapping itself holds at every speed: the sources' lift derivatives are the
model's speed-proportional terms (Y_uv u v, ...), its constant linear terms are 0."""

# ---- REMUS 100, Prestero (2001): dimensional coefficients ------------------------------------
PRESTERO = {
    "rho": 1030.0, "m": 30.48, "Izz": 3.45, "xg": 0.0, "L": 1.33,
    "X_udot": -0.93, "Y_vdot": -35.5, "Y_rdot": 1.93, "N_vdot": 1.93, "N_rdot": -4.88,
    "X_uu": -1.62,                      # axial drag, kg/m
    "X_vr": 35.5, "X_rr": -1.93,        # added-mass cross terms (= -Y_vdot, -Y_rdot)
    "Y_vv": -1310.0, "Y_rr": 0.632,     # cross-flow drag
    "N_vv": -3.18, "N_rr": -94.0,
    "Y_uv": -28.6, "Y_ur": 5.22,        # body and fin lift, with Y_ura = X_udot in Y_ur
    "N_uv": -24.0, "N_ur": -2.00,       # with the Munk moment N_uva = -(X_udot - Y_vdot)
    "Y_uudr": 9.64, "N_uudr": -6.15,    # rudder (upper and lower fins together), per rad
    "X_prop": 3.86, "n_prop_rpm": 1500.0, "u_trim": 1.51,   # the thesis's trim point
}
REMUS_ASSUMED = {
    "D_p": 0.14,          # 5.5 in propeller
    "speed_max": 2.5,     # manufacturer's top speed, m/s: sets the thrust bound
    "rudder_max_deg": 20.0,
}

# ---- NPS AUV II, Healey and Lienard (1993): non-dimensional (prime) coefficients -------------
HEALEY = {
    "rho": 1000.0, "L": 5.3, "W": 53400.0, "g": 9.8, "Iz": 13587.0, "xg": 0.0,
    "X_udot": -7.6e-3, "Y_vdot": -5.5e-2, "Y_rdot": 1.2e-3, "N_vdot": 1.2e-3, "N_rdot": -3.4e-3,
    "Y_v": -1.0e-1, "Y_r": 3.0e-2, "N_v": -7.4e-3, "N_r": -1.6e-2,
    "Y_dr": 2.7e-2, "N_dr": -1.3e-2,
    "X_vr": 2.0e-2, "X_rr": 4.0e-3, "X_vv": 5.3e-2,               # surge: turn and drift
    "X_drdr": -1.0e-2, "X_rdr": -1.0e-3, "X_vdr": 1.7e-3,          # surge: rudder drag
    "Cd0": 3.85e-3, "prop_gain": 1.2e-2,          # X_prop = Cd0 (|e| e - 1), e = 0.012 n / u
    "cross_flow_cd_h": 0.6, "strips": 11,          # MSS npsauv.m: 11 strips of L/10
    "n_max_rpm": 1500.0, "rudder_max_deg": 20.0,
}
NPS_ASSUMED = {"D_p": 0.39}   # only rho K_T D_p^4 enters; a diameter makes K_T readable


def remus_params() -> dict[str, float]:
    """Prestero's table in the model's terms (each line one step of data/PARAMETERS.md)."""
    t = PRESTERO
    fin_lift = t["Y_uudr"]                       # Y = Y_uudr u^2 dr: both fins, per rad
    l_delta = -t["N_uudr"] / t["Y_uudr"]         # the fins' lever behind the origin
    c_munk = t["Y_vdot"] - t["X_udot"]           # the model's own Munk moment, per u v
    # the model writes the fins' incidence lift -rho C_L U v (Eq. 5, -2 q beta_f) and its
    # moment itself: those parts leave the lift derivatives
    return {
        "rho": t["rho"], "m": t["m"], "Iz": t["Izz"], "xg": t["xg"],
        "X_udot": t["X_udot"], "Y_vdot": t["Y_vdot"], "Y_rdot": t["Y_rdot"],
        "N_vdot": t["N_vdot"], "N_rdot": t["N_rdot"],
        "X_u": 0.0, "Y_v": 0.0, "Y_r": 0.0, "N_v": 0.0, "N_r": 0.0,
        "D_quad": -t["X_uu"],
        "Y_vv": t["Y_vv"], "Y_rr": t["Y_rr"], "N_vv": t["N_vv"], "N_rr": t["N_rr"],
        "Y_uv": t["Y_uv"] + fin_lift,
        "Y_ur": t["Y_ur"] - t["X_udot"],                 # Y_ura = X_udot is the model's C_A
        "N_uv": t["N_uv"] - c_munk - l_delta * fin_lift,
        "N_ur": t["N_ur"] - t["Y_rdot"],                 # N_ura = Y_rdot is the model's C_A
        "C_L": fin_lift / t["rho"],                      # per rudder: d4 - d2 = 2 dr
        "l_delta": l_delta,
        "K_T": t["X_prop"] / (t["rho"] * (t["n_prop_rpm"] / 60.0) ** 2
                              * REMUS_ASSUMED["D_p"] ** 4),
        "D_p": REMUS_ASSUMED["D_p"],
    }


def remus_bounds() -> dict[str, list[float]]:
    thrust = round(-PRESTERO["X_uu"] * REMUS_ASSUMED["speed_max"] ** 2, 3)
    rudder = REMUS_ASSUMED["rudder_max_deg"]
    return {"F_T": [-thrust, thrust], "delta2_deg": [-rudder, rudder],
            "delta4_deg": [-rudder, rudder]}


def _healey_scales() -> tuple[float, float, float, float]:
    t = HEALEY
    half = t["rho"] / 2.0
    return half * t["L"] ** 2, half * t["L"] ** 3, half * t["L"] ** 4, half * t["L"] ** 5


def healey_cross_flow() -> tuple[float, float, float, float]:
    """(Y_vv, Y_rr, N_vv, N_rr) of the strip integral -rho/2 sum C_d h (v + x r)|v + x r| dx
    split into its pure-sway and pure-yaw parts (its v r cross terms are left out)."""
    t = HEALEY
    dx = t["L"] / (t["strips"] - 1)
    xs = [-t["L"] / 2.0 + k * dx for k in range(int(t["strips"]))]
    k = -t["rho"] / 2.0 * 0.5 * t["cross_flow_cd_h"] * dx
    return (k * len(xs), k * sum(x * abs(x) for x in xs) + 0.0, k * sum(xs) + 0.0,
            k * sum(x * x * abs(x) for x in xs))


def nps_params() -> dict[str, float]:
    """Healey and Lienard's coefficients made dimensional and written in the model's terms."""
    t = HEALEY
    r2, r3, r4, r5 = _healey_scales()
    m = t["W"] / t["g"]
    x_udot, y_vdot = r3 * t["X_udot"], r3 * t["Y_vdot"]
    y_rdot, n_vdot, n_rdot = r4 * t["Y_rdot"], r4 * t["N_vdot"], r5 * t["N_rdot"]
    fin_lift = r2 * t["Y_dr"]                    # Y = fin_lift u^2 dr
    l_delta = -(r3 * t["N_dr"]) / fin_lift
    c_munk = y_vdot - x_udot
    y_vv, y_rr, n_vv, n_rr = healey_cross_flow()
    thrust_per_rev2 = r2 * t["Cd0"] * (t["prop_gain"] * 2.0 * math.pi) ** 2
    # Healey's linear derivatives are totals (no separate added-mass Coriolis): the model's
    # C_A terms and the fins' incidence lift are taken out of them
    return {
        "rho": t["rho"], "m": m, "Iz": t["Iz"], "xg": t["xg"],
        "X_udot": x_udot, "Y_vdot": y_vdot, "Y_rdot": y_rdot, "N_vdot": n_vdot,
        "N_rdot": n_rdot,
        "X_u": 0.0, "Y_v": 0.0, "Y_r": 0.0, "N_v": 0.0, "N_r": 0.0,
        "D_quad": r2 * t["Cd0"],
        "Y_vv": y_vv, "Y_rr": y_rr, "N_vv": n_vv, "N_rr": n_rr,
        "Y_uv": r2 * t["Y_v"] + fin_lift,
        "Y_ur": r3 * t["Y_r"] - x_udot,
        "N_uv": r3 * t["N_v"] - c_munk - l_delta * fin_lift,
        "N_ur": r4 * t["N_r"] - y_rdot,
        "C_L": fin_lift / t["rho"],
        "l_delta": l_delta,
        "K_T": thrust_per_rev2 / (t["rho"] * NPS_ASSUMED["D_p"] ** 4),
        "D_p": NPS_ASSUMED["D_p"],
    }


def nps_bounds() -> dict[str, list[float]]:
    p = nps_params()
    thrust = round(p["rho"] * p["K_T"] * p["D_p"] ** 4 * (HEALEY["n_max_rpm"] / 60.0) ** 2, 2)
    rudder = HEALEY["rudder_max_deg"]
    return {"F_T": [-thrust, thrust], "delta2_deg": [-rudder, rudder],
            "delta4_deg": [-rudder, rudder]}


# ---- the sources' own equations (horizontal plane, still water) -------------------------------
Dynamics = Callable[[list[float], float, float], list[float]]


def _solve3(a: list[list[float]], b: list[float]) -> list[float]:
    """a x = b for the 3 x 3 mass matrix (surge apart, a 2 x 2 sway-yaw block)."""
    det = a[1][1] * a[2][2] - a[1][2] * a[2][1]
    return [b[0] / a[0][0], (a[2][2] * b[1] - a[1][2] * b[2]) / det,
            (a[1][1] * b[2] - a[2][1] * b[1]) / det]


def prestero_dynamics(nu: list[float], thrust: float, rudder: float) -> list[float]:
    """Prestero's surge, sway and yaw equations with his table (rudder > 0: Y > 0)."""
    t = PRESTERO
    u, v, r = nu
    m = t["m"]
    f = [t["X_uu"] * u * abs(u) + (t["X_vr"] + m) * v * r + t["X_rr"] * r * r + thrust,
         t["Y_vv"] * v * abs(v) + t["Y_rr"] * r * abs(r) + t["Y_uv"] * u * v
         + (t["Y_ur"] - m) * u * r + t["Y_uudr"] * u * u * rudder,
         t["N_vv"] * v * abs(v) + t["N_rr"] * r * abs(r) + t["N_uv"] * u * v
         + t["N_ur"] * u * r + t["N_uudr"] * u * u * rudder]
    a = [[m - t["X_udot"], 0.0, 0.0], [0.0, m - t["Y_vdot"], -t["Y_rdot"]],
         [0.0, -t["N_vdot"], t["Izz"] - t["N_rdot"]]]
    return _solve3(a, f)


def healey_dynamics(nu: list[float], thrust: float, rudder: float) -> list[float]:
    """Healey and Lienard's horizontal-plane equations (MSS npsauv.m with w = p = q = 0), the
    thrust given as a force instead of a shaft speed."""
    t = HEALEY
    u, v, r = nu
    r2, r3, r4, r5 = _healey_scales()
    m = t["W"] / t["g"]
    dx = t["L"] / (t["strips"] - 1)
    strips = [-t["L"] / 2.0 + k * dx for k in range(int(t["strips"]))]
    cy = sum(0.5 * t["cross_flow_cd_h"] * (v + x * r) * abs(v + x * r) * dx for x in strips)
    cn = sum(0.5 * t["cross_flow_cd_h"] * (v + x * r) * abs(v + x * r) * x * dx for x in strips)
    f = [(m + r3 * t["X_vr"]) * v * r + r4 * t["X_rr"] * r * r + r2 * t["X_vv"] * v * v
         + r2 * (t["X_drdr"] * u * u * rudder + t["X_vdr"] * u * v) * rudder
         + r3 * t["X_rdr"] * u * r * rudder - r2 * t["Cd0"] * u * abs(u) + thrust,
         r2 * t["Y_v"] * u * v + r3 * t["Y_r"] * u * r - m * u * r
         + r2 * t["Y_dr"] * u * u * rudder - t["rho"] / 2.0 * cy,
         r3 * t["N_v"] * u * v + r4 * t["N_r"] * u * r + r3 * t["N_dr"] * u * u * rudder
         - t["rho"] / 2.0 * cn]
    a = [[m - r3 * t["X_udot"], 0.0, 0.0], [0.0, m - r3 * t["Y_vdot"], -r4 * t["Y_rdot"]],
         [0.0, -r4 * t["N_vdot"], t["Iz"] - r5 * t["N_rdot"]]]
    return _solve3(a, f)


def steady_turn(dynamics: Dynamics, speed: float, thrust: float, rudder: float,
                dt: float = 0.02, duration: float = 300.0) -> dict[str, float]:
    """The source's turn from straight at @p speed with @p thrust and @p rudder held (RK4):
    the diameter 2 U / |r| of the settled turn, its yaw rate and speed."""
    nu = [speed, 0.0, 0.0]
    for _ in range(round(duration / dt)):
        k1 = dynamics(nu, thrust, rudder)
        k2 = dynamics([a + 0.5 * dt * b for a, b in zip(nu, k1)], thrust, rudder)
        k3 = dynamics([a + 0.5 * dt * b for a, b in zip(nu, k2)], thrust, rudder)
        k4 = dynamics([a + dt * b for a, b in zip(nu, k3)], thrust, rudder)
        nu = [a + dt / 6.0 * (b + 2.0 * c + 2.0 * d + e) for a, b, c, d, e in
              zip(nu, k1, k2, k3, k4)]
    u, v, r = nu
    speed_turn = math.hypot(u, v)
    return {"diameter_m": round(2.0 * speed_turn / abs(r), 2), "yaw_rate_radps": round(r, 4),
            "speed_mps": round(speed_turn, 3)}


def source_checks(dynamics: Dynamics, params: dict[str, float], bounds: dict[str, Any],
                  drag: Callable[[float], float]) -> dict[str, object]:
    """What the source's own equations do at the design speed and full rudder."""
    rudder = math.radians(bounds["delta2_deg"][1])
    thrust = drag(DESIGN_SPEED)
    top = bounds["F_T"][1]
    return {
        "source_model": "the source's equations, tools/vehicle_sources.py",
        f"source_thrust_for_{DESIGN_SPEED}_mps_N": round(thrust, 3),
        "source_steady_speed_at_full_thrust_mps": round(
            math.sqrt(top / params["D_quad"]), 3),
        f"source_turn_full_rudder_at_{DESIGN_SPEED}_mps": steady_turn(
            dynamics, DESIGN_SPEED, thrust, rudder),
    }


def documents() -> dict[str, dict[str, Any]]:
    remus, nps = remus_params(), nps_params()
    remus_b, nps_b = remus_bounds(), nps_bounds()
    return {
        "remus100.json": {
            "name": "remus100",
            "about": "REMUS 100 (length 1.33 m, diameter 0.19 m, 30.5 kg), mapped from "
                     "Prestero (2001), MIT/WHOI thesis, coefficient table of ch. 4, by "
                     "tools/vehicle_sources.py; every step in PARAMETERS.md.",
            **{k: round(v, 6) + 0.0 for k, v in remus.items()}, "bounds": remus_b,
            "checks": source_checks(prestero_dynamics, remus, remus_b,
                                    lambda u: -PRESTERO["X_uu"] * u * u),
        },
        "nps_auv2.json": {
            "name": "nps_auv2",
            "about": "NPS AUV II (length 5.3 m, 5449 kg), mapped from Healey and Lienard "
                     "(1993), IEEE J. Oceanic Eng. 18(3), by tools/vehicle_sources.py; every "
                     "step in PARAMETERS.md.",
            **{k: round(v, 6) + 0.0 for k, v in nps.items()}, "bounds": nps_b,
            "checks": source_checks(healey_dynamics, nps, nps_b,
                                    lambda u: nps["D_quad"] * u * u),
        },
    }


def write_or_check(files: dict[Path, dict[str, Any]], check: bool, tool: str) -> int:
    """Writes each document of @p files as JSON (1-space indent), or with @p check only compares
    it with the file there: 1, naming the files that differ, when any does."""
    stale = []
    for path, document in files.items():
        text = json.dumps(document, indent=1) + "\n"
        if check:
            if not path.is_file() or path.read_text(encoding="utf-8") != text:
                stale.append(path.name)
        else:
            path.write_text(text, encoding="utf-8")
            print(f"wrote {path}")
    if stale:
        print(f"differ from {tool}: {', '.join(stale)}", file=sys.stderr)
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="compare with the files in data/ instead of writing them")
    args = parser.parse_args(argv)
    files = {DATA / name: document for name, document in documents().items()}
    return write_or_check(files, args.check, "tools/vehicle_sources.py")


if __name__ == "__main__":
    sys.exit(main())
