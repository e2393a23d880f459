"""The vehicle's published checks (data/c_auv4_surrogate.json "checks", data/PARAMETERS.md)
reproduced by simulating the C plant, and the model's refusal of bad arguments.

A rejected call must return the documented status and write nothing: every output buffer is
prefilled with a sentinel and compared afterwards.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from pyharness import Model, Native, maneuvers
from pyharness.model import NU, NX, U
from pyharness.params import params_struct, read_document, struct_fields

CHECKS = read_document()["checks"]
CRUISE = 1.8
RUDDER = math.radians(15.0)
# data/PARAMETERS.md, "What the set does": steady surge speed at these thrusts.
STEADY_SPEEDS = {50.0: 1.078, 100.0: 1.577, 150.0: 1.962, 200.0: 2.286, 249.8: 2.571}
# ... and the steady turn at +-15 deg and cruise thrust: speed and drift angle.
TURN_SPEED, TURN_DRIFT_DEG = 1.47, -6.5
SENTINEL = -7777.25  # exactly representable in float and double


def relative_error(got: float, expected: float) -> float:
    return abs(got - expected) / abs(expected)


# ---- the published behaviour of the vehicle --------------------------------------------------

def test_thrust_for_cruise_speed(model: Model) -> None:
    thrust = model.thrust_for_surge_speed(CRUISE)
    assert relative_error(thrust, CHECKS["thrust_for_1.8_mps_N"]) <= 0.01
    assert relative_error(maneuvers.simulated_steady_speed(model, thrust), CRUISE) <= 0.01


@pytest.mark.parametrize("thrust", sorted(STEADY_SPEEDS))
def test_steady_speed_against_thrust(model: Model, thrust: float) -> None:
    """Both the simulated straight run from rest and the C bisection give the table's speed."""
    expected = STEADY_SPEEDS[thrust]
    assert relative_error(maneuvers.simulated_steady_speed(model, thrust), expected) <= 0.01
    assert relative_error(model.steady_surge_speed(thrust), expected) <= 0.01


def test_full_thrust_speed(model: Model) -> None:
    full = float(model.ptr.p.F_T_max)
    speed = maneuvers.simulated_steady_speed(model, full)
    assert relative_error(speed, CHECKS["steady_speed_at_full_thrust_mps"]) <= 0.01


def test_turning_circle_at_cruise_thrust(model: Model) -> None:
    thrust = model.thrust_for_surge_speed(CRUISE)
    starboard = maneuvers.turning_circle(model, RUDDER, thrust)
    assert relative_error(starboard.diameter,
                          CHECKS["turning_diameter_15deg_const_thrust_m"]) <= 0.05
    assert relative_error(starboard.yaw_rate,
                          CHECKS["turning_yaw_rate_15deg_const_thrust_radps"]) <= 0.05
    assert relative_error(starboard.speed, TURN_SPEED) <= 0.05
    assert relative_error(math.degrees(starboard.drift_angle), TURN_DRIFT_DEG) <= 0.05
    # d2 = +15, d4 = -15 deg turns to starboard; the port turn is its exact mirror image.
    port = maneuvers.turning_circle(model, -RUDDER, thrust)
    assert starboard.yaw_rate > 0.0
    assert (port.yaw_rate, port.speed, port.drift_angle) == (
        -starboard.yaw_rate, starboard.speed, -starboard.drift_angle)
    # The circle fit (float64 least squares) sees exactly mirrored points.
    assert port.diameter == pytest.approx(starboard.diameter, rel=1e-12)


def test_surge_time_constant_at_cruise(model: Model) -> None:
    tau = maneuvers.surge_time_constant(model, CRUISE)
    assert relative_error(tau, CHECKS["surge_time_constant_at_1.8_mps_s"]) <= 0.05


def test_sway_yaw_eigenvalues_at_cruise(model: Model) -> None:
    eigenvalues = maneuvers.sway_yaw_eigenvalues(model, CRUISE)
    assert np.all(np.abs(eigenvalues.imag) == 0.0), "sway-yaw modes should be real"
    for got, expected in zip(sorted(eigenvalues.real), sorted(CHECKS[
            "sway_yaw_eigenvalues_at_1.8_mps"])):
        assert relative_error(got, expected) <= 0.02


# ---- bad arguments ---------------------------------------------------------------------------

def status_code(lib: Native, name: str) -> int:
    return int(getattr(lib.lib, "AUVMPC_STATUS_" + name.upper()))


def sentinel(lib: Native, count: int) -> Any:
    return lib.reals(np.full(count, SENTINEL))


def untouched(lib: Native, buffer: Any) -> bool:
    return bool(np.all(lib.to_numpy(buffer) == SENTINEL))


def cruise_arguments(model: Model) -> tuple[np.ndarray, np.ndarray]:
    x = maneuvers.cruise_state(CRUISE)
    return x, np.array([model.thrust_for_surge_speed(CRUISE), 0.1, -0.1])


def current_ptr(lib: Native, speed: float, direction: float) -> Any:
    return lib.ffi.new("auvmpc_model_current *", {"speed": speed, "direction": direction})


def plant_status(model: Model, x: Any, u: Any, current: Any = None) -> tuple[int, bool]:
    """(status of auvmpc_model_plant_derivative, whether its output stayed untouched)."""
    lib = model.native
    out = sentinel(lib, NX)
    cur = lib.ffi.NULL if current is None else current
    status = lib.status("auvmpc_model_plant_derivative", model.ptr, lib.reals(x, NX),
                        lib.reals(u, NU), cur, out)
    return status, untouched(lib, out)


BAD_NUMBERS = [math.nan, math.inf, -math.inf]


@pytest.mark.parametrize("bad", BAD_NUMBERS)
@pytest.mark.parametrize("index", range(NX))
def test_non_finite_state_is_refused(model: Model, index: int, bad: float) -> None:
    x, u = cruise_arguments(model)
    x[index] = bad
    assert plant_status(model, x, u) == (status_code(model.native, "non_finite"), True)


@pytest.mark.parametrize("bad", BAD_NUMBERS)
@pytest.mark.parametrize("index", range(NU))
def test_non_finite_input_is_refused(model: Model, index: int, bad: float) -> None:
    x, u = cruise_arguments(model)
    u[index] = bad
    assert plant_status(model, x, u) == (status_code(model.native, "non_finite"), True)


@pytest.mark.parametrize("bad", BAD_NUMBERS)
@pytest.mark.parametrize("field", ["speed", "direction"])
def test_non_finite_current_is_refused(model: Model, field: str, bad: float) -> None:
    lib = model.native
    current = current_ptr(lib, 0.5, 0.3)
    setattr(current, field, bad)
    x, u = cruise_arguments(model)
    assert plant_status(model, x, u, current) == (status_code(lib, "non_finite"), True)


def test_negative_current_speed_is_out_of_domain(model: Model) -> None:
    lib = model.native
    x, u = cruise_arguments(model)
    assert plant_status(model, x, u, current_ptr(lib, -0.5, 0.3)) == (
        status_code(lib, "out_of_domain"), True)


def test_negative_current_speed_is_refused(model: Model) -> None:
    """The call fails and writes nothing."""
    x, u = cruise_arguments(model)
    status, clean = plant_status(model, x, u, current_ptr(model.native, -0.5, 0.3))
    assert status != status_code(model.native, "ok") and clean


def test_overflowing_result_is_refused(model: Model) -> None:
    """A finite surge speed whose drag D_quad u^2 exceeds the library's ordinary range: the
    result is not finite, so it must not reach the caller. max^0.45 of the real type is inside
    AUVMPC_BIG (1e30 float, 1e150 double) while its square over the surge mass is beyond it."""
    x, u = cruise_arguments(model)
    x[U] = float(np.finfo(model.native.np_dtype).max) ** 0.45
    assert plant_status(model, x, u) == (status_code(model.native, "non_finite"), True)


@pytest.mark.parametrize("dt, expected", [(0.0, "out_of_domain"), (-0.1, "out_of_domain"),
                                          (math.nan, "non_finite"), (math.inf, "non_finite"),
                                          (-math.inf, "non_finite")])
def test_rk4_step_refuses_a_bad_step(model: Model, dt: float, expected: str) -> None:
    lib = model.native
    x, u = cruise_arguments(model)
    out = sentinel(lib, NX)
    status = lib.status("auvmpc_model_plant_rk4_step", model.ptr, lib.reals(x), lib.reals(u),
                        lib.ffi.NULL, dt, out)
    assert (status, untouched(lib, out)) == (status_code(lib, expected), True)


def test_rk4_step_refuses_a_bad_state_in_place(model: Model) -> None:
    """x_next may alias x: a rejected step leaves the caller's state as it was."""
    lib = model.native
    x, u = cruise_arguments(model)
    x[1] = math.nan
    state = lib.reals(x)
    status = lib.status("auvmpc_model_plant_rk4_step", model.ptr, state, lib.reals(u),
                        lib.ffi.NULL, 0.1, state)
    assert status == status_code(lib, "non_finite")
    np.testing.assert_array_equal(lib.to_numpy(state), x.astype(lib.np_dtype))


def test_jacobians_refuse_a_bad_state(model: Model) -> None:
    lib = model.native
    x, u = cruise_arguments(model)
    x[3] = math.inf
    dfdx, dfdu = sentinel(lib, NX * NX), sentinel(lib, NX * NU)
    status = lib.status("auvmpc_model_controller_jacobians", model.ptr, lib.reals(x),
                        lib.reals(u), dfdx, dfdu)
    assert status == status_code(lib, "non_finite")
    assert untouched(lib, dfdx) and untouched(lib, dfdu)


@pytest.mark.parametrize("function", ["auvmpc_model_propeller_speed",
                                      "auvmpc_model_steady_surge_speed",
                                      "auvmpc_model_thrust_for_surge_speed"])
@pytest.mark.parametrize("bad", BAD_NUMBERS)
def test_scalar_functions_refuse_non_finite_arguments(model: Model, function: str,
                                                      bad: float) -> None:
    lib = model.native
    out = sentinel(lib, 1)
    assert lib.status(function, model.ptr, bad, out) == status_code(lib, "non_finite")
    assert untouched(lib, out)


def test_thrust_for_an_absurd_speed_is_refused(model: Model) -> None:
    lib = model.native
    out = sentinel(lib, 1)
    speed = float(np.finfo(lib.np_dtype).max) ** 0.45  # as in test_overflowing_result_is_refused
    assert lib.status("auvmpc_model_thrust_for_surge_speed", model.ptr, speed, out) == (
        status_code(lib, "non_finite"))
    assert untouched(lib, out)


def uninitialised_models(lib: Native) -> list[Any]:
    """A zeroed struct and one full of garbage bytes: neither was made by auvmpc_model_init."""
    zeroed = lib.ffi.new("auvmpc_model *")
    garbage = lib.ffi.new("auvmpc_model *")
    lib.ffi.memmove(garbage, b"\xab" * lib.ffi.sizeof("auvmpc_model"),
                    lib.ffi.sizeof("auvmpc_model"))
    return [zeroed, garbage]


@pytest.mark.parametrize("which", ["zeroed", "garbage"])
def test_uninitialised_model_is_refused(lib: Native, which: str) -> None:
    model = uninitialised_models(lib)[["zeroed", "garbage"].index(which)]
    x, u = maneuvers.cruise_state(CRUISE), np.array([100.0, 0.0, 0.0])
    expected = status_code(lib, "not_initialized")
    outs = [sentinel(lib, n) for n in (NX, NX, NX, NX * NX, NX * NU, 1, 1, 1)]
    calls = [
        ("auvmpc_model_plant_derivative", lib.reals(x), lib.reals(u), lib.ffi.NULL, outs[0]),
        ("auvmpc_model_controller_derivative", lib.reals(x), lib.reals(u), outs[1]),
        ("auvmpc_model_plant_rk4_step", lib.reals(x), lib.reals(u), lib.ffi.NULL, 0.1, outs[2]),
        ("auvmpc_model_controller_jacobians", lib.reals(x), lib.reals(u), outs[3], outs[4]),
        ("auvmpc_model_propeller_speed", 100.0, outs[5]),
        ("auvmpc_model_steady_surge_speed", 100.0, outs[6]),
        ("auvmpc_model_thrust_for_surge_speed", 1.8, outs[7]),
    ]
    for function, *args in calls:
        assert lib.status(function, model, *args) == expected, function
    assert all(untouched(lib, out) for out in outs)


def test_null_pointers_are_invalid_arguments(model: Model) -> None:
    lib, null = model.native, model.native.ffi.NULL
    x, u = lib.reals(maneuvers.cruise_state(CRUISE)), lib.reals([100.0, 0.0, 0.0])
    out = sentinel(lib, NX)
    expected = status_code(lib, "invalid_argument")
    for args in [(null, x, u, null, out), (model.ptr, null, u, null, out),
                 (model.ptr, x, null, null, out), (model.ptr, x, u, null, null)]:
        assert lib.status("auvmpc_model_plant_derivative", *args) == expected
    assert lib.status("auvmpc_model_plant_rk4_step", model.ptr, x, u, null, 0.1, null) == (
        expected)
    assert lib.status("auvmpc_model_params_validate", null, null) == expected
    assert lib.status("auvmpc_model_init", null, params_struct(lib)) == expected
    assert untouched(lib, out)


# ---- bad parameters --------------------------------------------------------------------------

def _non_pd_coupling(fields: dict[str, float]) -> None:
    # The symmetric part of M gets an off-diagonal term larger than its diagonal's geometric mean.
    fields["Y_rdot"] = -10.0 * (fields["m"] - fields["Y_vdot"])


BAD_PARAMETERS = {
    "negative mass": ({"m": -545.0}, "out_of_domain"),
    "zero mass": ({"m": 0.0}, "out_of_domain"),
    "zero density": ({"rho": 0.0}, "out_of_domain"),
    "negative inertia": ({"Iz": -1.0}, "out_of_domain"),
    "zero thrust coefficient": ({"K_T": 0.0}, "out_of_domain"),
    "zero propeller diameter": ({"D_p": 0.0}, "out_of_domain"),
    "negative quadratic drag": ({"D_quad": -1.0}, "out_of_domain"),
    "negative lift": ({"C_L": -0.1}, "out_of_domain"),
    "surge damping that feeds energy": ({"X_u": 1.0}, "out_of_domain"),
    "unordered thrust bounds": ({"F_T_min": 249.8, "F_T_max": -249.8}, "out_of_domain"),
    "empty thrust range": ({"F_T_min": 10.0, "F_T_max": 10.0}, "out_of_domain"),
    "unordered rudder bounds": ({"delta2_min": 0.2, "delta2_max": -0.2}, "out_of_domain"),
    "rudder bound at 90 deg": ({"delta4_max": math.pi / 2.0}, "out_of_domain"),
    "negative surge mass (M not PD)": ({"X_udot": 600.0}, "not_positive_definite"),
    "strong coupling (M not PD)": (_non_pd_coupling, "not_positive_definite"),
    "NaN coefficient": ({"N_r": math.nan}, "non_finite"),
    "infinite bound": ({"F_T_max": math.inf}, "non_finite"),
}


def bad_params(lib: Native, change: Any) -> Any:
    fields = struct_fields(lib)
    if callable(change):
        change(fields)
    else:
        fields.update(change)
    return lib.ffi.new("auvmpc_model_params *", fields)


@pytest.mark.parametrize("case", BAD_PARAMETERS)
def test_bad_parameters_are_refused_and_leave_the_model_alone(lib: Native, case: str) -> None:
    change, expected = BAD_PARAMETERS[case]
    params = bad_params(lib, change)
    assert lib.status("auvmpc_model_params_validate", params, lib.ffi.NULL) == (
        status_code(lib, expected))
    for before in [*uninitialised_models(lib), Model(lib).ptr]:
        snapshot = bytes(lib.ffi.buffer(before))
        assert lib.status("auvmpc_model_init", before, params) == status_code(lib, expected)
        assert bytes(lib.ffi.buffer(before)) == snapshot


def test_any_nan_or_infinite_field_is_non_finite(lib: Native) -> None:
    for field in struct_fields(lib):
        for bad in BAD_NUMBERS:
            params = bad_params(lib, {field: bad})
            detail = lib.ffi.new("auvmpc_status_detail *")
            assert lib.status("auvmpc_model_params_validate", params, detail) == (
                status_code(lib, "non_finite")), (field, bad)
            # the detail names the very field, and the rule it broke
            name = lib.ffi.string(lib.lib.auvmpc_status_field_name(detail.field)).decode()
            assert name == f"model.{field}", (field, bad)
            assert detail.rule == lib.lib.AUVMPC_RULE_FINITE


def test_init_with_null_params_leaves_the_model_alone(model: Model) -> None:
    lib = model.native
    snapshot = bytes(lib.ffi.buffer(model.ptr))
    assert lib.status("auvmpc_model_init", model.ptr, lib.ffi.NULL) == (
        status_code(lib, "invalid_argument"))
    assert bytes(lib.ffi.buffer(model.ptr)) == snapshot
