"""The harness itself: both real types in one process, the generated declarations, status
names, parameter files, the array wrappers and the command line."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pyharness import AuvmpcError, Model, Native, ParameterError, load, paths
from pyharness.__main__ import main
from pyharness.model import NU, NX, PSI, U, V
from pyharness.native import ValidationError
from pyharness.params import OPTIONAL_COEFFICIENTS, read_document, read_vehicle, struct_fields
from pyharness.testing import assert_within, f64, term_scale

N_PARAMS = 33  # reals in auvmpc_model_params (model.h)


# ---- loading ---------------------------------------------------------------------------------

def test_both_real_types_live_in_one_process() -> None:
    double, single = load("double"), load("float")
    assert (double.real, single.real) == ("double", "float")
    assert double.path != single.path and double.ffi is not single.ffi
    assert (double.np_dtype, single.np_dtype) == (np.float64, np.float32)
    assert (double.eps, single.eps) == (np.finfo(np.float64).eps, np.finfo(np.float32).eps)
    assert load("double") is double, "each real type is loaded once"


def test_real_types_agree_within_float_tolerance() -> None:
    """The float library really runs its own float code (RTLD_LOCAL keeps the two sets of
    symbols apart): it matches the double one to a few float eps of the term scale, and it is
    not bit-identical to it."""
    double, single = Model(load("double")), Model(load("float"))
    rng = np.random.default_rng(7)
    differs = False
    for _ in range(50):
        x = np.array([*rng.uniform(-100, 100, 2), rng.uniform(-math.pi, math.pi),
                      rng.uniform(-0.5, 3), rng.uniform(-1, 1), rng.uniform(-0.5, 0.5)])
        u = np.array([rng.uniform(-249.8, 249.8), *rng.uniform(-0.26, 0.26, 2)])
        x, u = x.astype(np.float32).astype(np.float64), u.astype(np.float32).astype(np.float64)
        got, expected = single.controller_derivative(x, u), double.controller_derivative(x, u)
        # Same arithmetic in both types; float rounds each step to eps_f: 16 eps_f of the scale.
        assert_within(single, got, expected, 16.0 * single.native.eps * term_scale(double, x, u))
        differs |= bool(np.any(f64(got) != expected))
    assert differs


def test_unknown_real_type_is_refused() -> None:
    with pytest.raises(ValueError, match="real type"):
        load("long double")


def test_libraries_are_built_when_missing(tmp_path: Path) -> None:
    """A fresh build directory gets configured and built by the first load (fresh clone)."""
    if shutil.which("cmake") is None:
        pytest.skip("cmake not installed")
    env = {**os.environ, paths.BUILD_DIR_ENV: str(tmp_path / "build")}
    code = "from pyharness import load; print(load('float').path)"
    result = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                            text=True, timeout=600, cwd=paths.REPO_ROOT)
    assert result.returncode == 0, result.stderr
    assert Path(result.stdout.strip()).parent == tmp_path / "build" / "pyharness"


# ---- declarations and statuses ---------------------------------------------------------------

def test_cdef_matches_the_real_type(lib: Native) -> None:
    ffi, real_size = lib.ffi, lib.ffi.sizeof("auvmpc_real")
    assert real_size == np.dtype(lib.np_dtype).itemsize
    assert ffi.sizeof("auvmpc_model_params") == N_PARAMS * real_size
    assert len(ffi.typeof("auvmpc_model_params").fields) == N_PARAMS
    # auvmpc_model opens with what the harness reads: the parameters and M (row-major 3 x 3).
    names = [name for name, _ in ffi.typeof("auvmpc_model").fields]
    assert names[:2] == ["p", "M"] and ffi.offsetof("auvmpc_model", "M") == ffi.sizeof(
        "auvmpc_model_params")
    assert ffi.sizeof(ffi.new("auvmpc_model *").M) == 9 * real_size
    assert ffi.sizeof("auvmpc_model_current") == 2 * real_size
    assert (lib.lib.AUVMPC_NX, lib.lib.AUVMPC_NU) == (NX, NU)


def test_every_status_has_its_name(lib: Native) -> None:
    enum = lib.ffi.typeof("auvmpc_status").elements
    count = lib.lib.AUVMPC_STATUS_COUNT
    assert sorted(code for code in enum if code != count) == list(range(count))
    for code in range(count):
        assert lib.status_name(code) == enum[code].removeprefix("AUVMPC_STATUS_").lower()
    assert lib.status_name(count) == "unknown"
    assert lib.status_name(1000) == "unknown"


def test_a_failed_call_raises_with_its_status(model: Model) -> None:
    x = np.zeros(NX)
    x[U] = math.nan
    with pytest.raises(AuvmpcError) as raised:
        model.derivative(x, np.zeros(NU))
    error = raised.value
    assert error.status_code == model.native.lib.AUVMPC_STATUS_NON_FINITE
    assert (error.status_name, error.function) == ("non_finite", "auvmpc_model_plant_derivative")
    assert "non_finite" in str(error)


def test_call_accepts_listed_statuses(model: Model) -> None:
    lib = model.native
    out = lib.empty(1)
    code = lib.lib.AUVMPC_STATUS_NON_FINITE
    assert lib.call("auvmpc_model_propeller_speed", model.ptr, math.nan, out,
                    accept={code}) == code


def test_buffers_check_their_length(lib: Native) -> None:
    with pytest.raises(ValueError, match="expected 6 values"):
        lib.reals([1.0, 2.0], NX)
    values = np.arange(6.0).reshape(2, 3)
    np.testing.assert_array_equal(lib.to_numpy(lib.reals(values), (2, 3)), values)


# ---- parameter files -------------------------------------------------------------------------

def test_parameters_are_loaded_in_si_units(lib: Native) -> None:
    document = read_document()
    fields = struct_fields(lib)
    assert len(fields) == N_PARAMS
    assert fields["m"] == document["m"]
    assert fields["F_T_max"] == document["bounds"]["F_T"][1]
    assert fields["delta2_min"] == math.radians(document["bounds"]["delta2_deg"][0])
    model = Model(lib)
    assert float(model.ptr.p.delta4_max) == pytest.approx(math.radians(15.0),
                                                         rel=lib.eps)
    lower, upper = model.input_bounds
    np.testing.assert_allclose(upper, [249.8, math.radians(15), math.radians(15)], rtol=lib.eps)
    np.testing.assert_array_equal(lower, -upper)


def test_parameters_from_a_dict_and_from_a_file(lib: Native, tmp_path: Path) -> None:
    document = read_document()
    document["m"] = 600.0
    path = tmp_path / "heavy.json"
    path.write_text(json.dumps(document))
    for source in (document, path, str(path)):
        assert float(Model(lib, source).ptr.p.m) == 600.0


def test_cross_flow_coefficients_are_optional(lib: Native) -> None:
    """The cross-flow drag coefficients may be left out of a file (the shipped one does): 0,
    the model without the terms; given, they reach the struct; a misspelling is unknown; the
    library's rules (Y_vv <= 0) are refused at the file's key."""
    document = read_document()
    assert not set(OPTIONAL_COEFFICIENTS) & set(document)
    fields = struct_fields(lib)
    assert all(fields[name] == 0.0 for name in OPTIONAL_COEFFICIENTS)
    assert int(Model(lib).ptr.cross_flow) == 0
    given = {"Y_vv": -200.0, "Y_rr": 2.0, "N_vv": -5.0, "N_rr": -30.0}
    model = Model(lib, {**document, **given})
    assert {name: float(getattr(model.ptr.p, name)) for name in given} == given
    assert int(model.ptr.cross_flow) == 1
    with pytest.raises(ParameterError, match=r"^\(inline\): Y_vvv: unknown field"):
        Model(lib, {**document, "Y_vvv": -1.0})
    with pytest.raises(ParameterError, match=r"^\(inline\): Y_vv: must be <= 0"):
        read_vehicle(lib, {**document, "Y_vv": 1.0})


def test_lift_coefficients_are_optional(lib: Native) -> None:
    """The lift coefficients likewise: left out (the shipped file), 0 and the terms off; given,
    they reach the struct and turn them on, of either sign (the library has no sign rule)."""
    assert int(Model(lib).ptr.lift) == 0
    given = {"Y_uv": -300.0, "Y_ur": 200.0, "N_uv": 150.0, "N_ur": -600.0}
    for sign in (1.0, -1.0):
        signed = {name: sign * value for name, value in given.items()}
        model = Model(lib, {**read_document(), **signed})
        assert {name: float(getattr(model.ptr.p, name)) for name in given} == signed
        assert int(model.ptr.lift) == 1 and int(model.ptr.cross_flow) == 0
    with pytest.raises(ParameterError, match=r"^\(inline\): Y_uvv: unknown field"):
        Model(lib, {**read_document(), "Y_uvv": -1.0})


def test_data_dir_adds_vehicles_and_keeps_the_shipped_ones(lib: Native, tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    # A file of the shipped name in $AUVMPC_DATA_DIR takes its place ...
    document = read_document()
    document["m"] = 600.0
    (tmp_path / paths.DEFAULT_PARAMS_FILE).write_text(json.dumps(document))
    monkeypatch.setenv(paths.DATA_DIR_ENV, str(tmp_path))
    assert paths.default_params_file() == tmp_path / paths.DEFAULT_PARAMS_FILE
    assert float(Model(lib).ptr.p.m) == 600.0
    # ... and a directory without it (or that does not exist) leaves the shipped data usable.
    monkeypatch.setenv(paths.DATA_DIR_ENV, str(tmp_path / "nowhere"))
    assert paths.default_params_file() == paths.shipped_data_dir() / paths.DEFAULT_PARAMS_FILE
    assert float(Model(lib).ptr.p.m) == read_document(paths.default_params_file())["m"]


def _edited(edit: dict) -> dict:
    document = read_document()
    for key, value in edit.items():
        if value is None:
            document.pop(key)
        else:
            document[key] = value
    return document


@pytest.mark.parametrize("edit, message", [
    ({"X_uu": 1.0}, r"^\(inline\): X_uu: unknown field \(known: C_L, "),
    ({"N_r": None}, r"^\(inline\): N_r: missing required field$"),
    ({"bounds": None}, r": bounds: missing required field$"),
    ({"bounds": {"F_T": [0, 1], "delta2_deg": [-1, 1]}}, r": bounds\.delta4: missing required"),
    ({"bounds": {"F_T": [0, 1], "delta2_deg": [-1, 1], "delta4_deg": [-1, 1], "rpm": [0, 1]}},
     r": bounds\.rpm: unknown field"),
    ({"bounds": {"F_T": [0], "delta2_deg": [-1, 1], "delta4_deg": [-1, 1]}},
     r": bounds\.F_T: must be \[lo, hi\]"),
    ({"m": "545"}, ": m: must be a number, not a string"),
    ({"m": True}, ": m: must be a number, not a boolean"),
])
def test_malformed_parameters_are_refused_clearly(lib: Native, edit: dict, message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        Model(lib, _edited(edit))


def test_parameters_the_library_rejects_raise(lib: Native) -> None:
    with pytest.raises(AuvmpcError) as raised:
        Model(lib, _edited({"m": -1.0}))
    assert (raised.value.status_name, raised.value.function) == (
        "out_of_domain", "auvmpc_model_params_validate")
    # the error names the field, the rule and the value, in the library's own words
    assert str(raised.value).endswith("model.m must be > 0 (got -1)")


def test_settings_errors_name_field_rule_and_value(lib: Native) -> None:
    settings = lib.ffi.new("auvmpc_autopilot_settings *")
    lib.call("auvmpc_autopilot_settings_default", lib.lib.AUVMPC_PRESET_DEFAULT,
             lib.lib.AUVMPC_GUIDANCE_LOS, settings)
    lib.validate("auvmpc_autopilot_settings_validate", settings)
    settings.schedule.rk4_steps = 0
    with pytest.raises(ValidationError) as raised:
        lib.validate("auvmpc_autopilot_settings_validate", settings)
    assert raised.value.status_name == "invalid_argument"
    assert raised.value.detail.startswith("schedule.rk4_steps must be in [1, ")
    assert raised.value.detail.endswith("(got 0)")
    settings.schedule.rk4_steps = 32
    settings.turning_radius_max = -1.0
    with pytest.raises(ValidationError) as raised:
        lib.validate("auvmpc_autopilot_settings_validate", settings)
    assert raised.value.detail == "autopilot.turning_radius_max must be >= 0 (got -1)"
    settings.turning_radius_max = 25.0
    settings.schedule.feedback_gain = 1.5
    with pytest.raises(ValidationError) as raised:
        lib.validate("auvmpc_autopilot_settings_validate", settings)
    assert raised.value.detail.startswith("schedule.feedback_gain must be in [0, 1]")
    settings.schedule.feedback_gain = 0.5
    settings.estimator.time_constant = -2.0
    with pytest.raises(ValidationError) as raised:
        lib.validate("auvmpc_estimator_settings_validate",
                     lib.ffi.addressof(settings, "estimator"))
    assert raised.value.detail == "estimator.time_constant must be > 0 (got -2)"


# ---- array wrappers --------------------------------------------------------------------------

def test_simulate_accepts_every_input_form(model: Model) -> None:
    x0 = np.array([1.0, -2.0, 0.3, 1.5, 0.1, 0.02])
    constant = np.array([120.0, 0.1, -0.1])
    steps, dt = 20, 0.1
    table = np.tile(constant, (steps, 1))
    runs = [model.simulate(x0, constant, dt, steps),
            model.simulate(x0, table, dt, steps),
            model.simulate(x0, lambda t, x: constant, dt, steps)]
    assert runs[0].shape == (steps + 1, NX) and runs[0].dtype == model.native.np_dtype
    np.testing.assert_array_equal(runs[0][0], x0.astype(model.native.np_dtype))
    for run in runs[1:]:
        np.testing.assert_array_equal(run, runs[0])
    by_steps = [x0]
    for _ in range(steps):
        by_steps.append(model.rk4_step(by_steps[-1], constant, dt))
    np.testing.assert_array_equal(np.array(by_steps, dtype=model.native.np_dtype), runs[0])
    with pytest.raises(ValueError, match="inputs"):
        model.simulate(x0, table[:5], dt, steps)


def test_simulate_feeds_the_state_to_a_feedback_law(model: Model) -> None:
    seen = []

    def law(t: float, x: np.ndarray) -> list[float]:
        seen.append((t, x[PSI]))
        return [100.0, -0.2 * x[PSI], 0.2 * x[PSI]]

    trajectory = model.simulate([0, 0, 0.5, 1.5, 0, 0], law, 0.1, 30)
    assert [t for t, _ in seen] == pytest.approx([0.1 * k for k in range(30)])
    assert [psi for _, psi in seen] == list(trajectory[:-1, PSI])


def test_current_is_passed_through(model: Model) -> None:
    """A beam current makes the water hit the hull from the side: sway acceleration appears,
    while the position rates still follow the velocity over ground."""
    x = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    still, beam = model.derivative(x, np.zeros(NU)), model.derivative(x, np.zeros(NU),
                                                                      (0.5, math.pi / 2.0))
    assert still[V] == 0.0 and beam[V] != 0.0
    np.testing.assert_array_equal(beam[:2], still[:2])


# ---- command line ----------------------------------------------------------------------------

def test_model_demo_prints_the_vehicle(lib: Native, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["model-demo", "--real", lib.real]) == 0
    out = capsys.readouterr().out
    assert f"real type {lib.real}" in out
    assert "thrust for 1.8 m/s: 127.75 N" in out
    assert "16.07" in out and "+15.0" in out and "-15.0" in out
    assert all(f"{t:8.1f}" in out for t in (50.0, 100.0, 150.0, 200.0, 249.8))


def test_command_line_help_lists_the_commands(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as raised:
        main(["--help"])
    assert raised.value.code == 0
    assert "model-demo" in capsys.readouterr().out


def test_module_runs_as_a_program() -> None:
    result = subprocess.run([sys.executable, "-m", "pyharness", "model-demo", "--real", "float",
                             "--thrusts", "100"], capture_output=True, text=True, timeout=120,
                            cwd=paths.REPO_ROOT, env={**os.environ,
                                                      "PYTHONPATH": str(paths.REPO_ROOT)})
    assert result.returncode == 0, result.stderr
    assert "real type float" in result.stdout
