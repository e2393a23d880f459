"""The simulated world (docs/WORLD_AND_CAMPAIGN.md) through the harness, each element checked
against an independent computation: the generator and the Gaussian draws against a Python
splitmix64 and Box-Muller (bit for bit in double, to the rounding in float); the noise against
its stated sigma; the rudder against its rate limit and its lag's closed form; a plant scale
factor against the steady speed of the quadratic resistance; the ideal world against today's
run, sample for sample. Then the mission checks of the world fields and of the fields bounded by
what the model can do, and the result fields on signals whose answer is known."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from pyharness import Native, paths, report, runner, world_build, world_metrics
from pyharness.mission import MissionError, Waypoint, load_mission, parse_mission

TABLE2 = paths.data_dir() / "c_auv4_table2.json"
MASK64 = (1 << 64) - 1


@pytest.fixture(scope="module")
def table2() -> dict[str, Any]:
    return json.loads(TABLE2.read_text())


def splitmix64(state: int) -> tuple[int, int]:
    """(new state, output) of splitmix64, as published."""
    state = (state + 0x9E3779B97F4A7C15) & MASK64
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    return state, z ^ (z >> 31)


def python_normals(seed: int, count: int) -> np.ndarray:
    """Box-Muller from 52-bit uniforms, in double, as sim.h documents."""
    state, out = seed, []
    for _ in range(count):
        state, a = splitmix64(state)
        state, b = splitmix64(state)
        u1 = ((a >> 12) + 0.5) * 2.0 ** -52
        u2 = ((b >> 12) + 0.5) * 2.0 ** -52
        out.append(math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2))
    return np.array(out)


def test_generator_matches_an_independent_splitmix64(lib: Native) -> None:
    rng = lib.ffi.new("auvmpc_sim_rng *")
    value = lib.ffi.new("unsigned long long *")
    lib.call("auvmpc_sim_rng_seed", rng, 2 ** 64 - 5)
    state = 2 ** 64 - 5
    for _ in range(50):
        lib.call("auvmpc_sim_rng_next", rng, value)
        state, expected = splitmix64(state)
        assert int(value[0]) == expected


def test_gaussian_draws_match_box_muller_and_the_seed(lib: Native) -> None:
    rng = lib.ffi.new("auvmpc_sim_rng *")
    out = lib.ffi.new("auvmpc_real *")
    lib.call("auvmpc_sim_rng_seed", rng, 11)
    got = []
    for _ in range(2000):
        lib.call("auvmpc_sim_rng_normal", rng, out)
        got.append(float(out[0]))
    expected = python_normals(11, 2000)
    if lib.real == "double":
        # libm against Python's math: the same correctly rounded functions on this machine
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
    else:
        np.testing.assert_array_equal(np.array(got, dtype=np.float32),
                                      expected.astype(np.float32))


def _measurement_noise(lib: Native, sigmas: dict[str, float], seed: int, count: int
                       ) -> np.ndarray:
    w = lib.ffi.new("auvmpc_sim_world_settings *")
    lib.call("auvmpc_sim_world_settings_default", w)
    for key, value in sigmas.items():
        setattr(w, key, value)
    w.seed = seed
    state = lib.ffi.new("auvmpc_sim_world_state *")
    lib.call("auvmpc_sim_world_start", w, state)
    m = lib.ffi.new("auvmpc_autopilot_measurement *")
    rows = []
    for _ in range(count):
        for i in range(6):
            m.state[i] = 0.0
        m.has_water_velocity = 1
        m.water_velocity[0] = m.water_velocity[1] = 0.0
        lib.call("auvmpc_sim_world_measure", w, state, m)
        rows.append([*(float(m.state[i]) for i in range(6)), float(m.water_velocity[0]),
                     float(m.water_velocity[1])])
    return np.array(rows)


def test_state_noise_has_the_stated_sigma_and_comes_from_the_seed(lib: Native) -> None:
    sigmas = {"noise_position": 0.5, "noise_heading": math.radians(0.5),
              "noise_velocity": 0.02, "noise_yaw_rate": math.radians(0.2)}
    n = 20000
    noise = _measurement_noise(lib, sigmas, 7, n)
    want = np.array([0.5, 0.5, math.radians(0.5), 0.02, 0.02, math.radians(0.2), 0.02, 0.02])
    sd = noise.std(axis=0)
    # 5 standard errors of a standard deviation: sigma / sqrt(2 n)
    assert np.all(np.abs(sd - want) <= 5.0 * want / math.sqrt(2 * n)), sd / want
    assert np.all(np.abs(noise.mean(axis=0)) <= 5.0 * want / math.sqrt(n))
    # independent axes
    corr = np.corrcoef(noise.T)
    assert np.all(np.abs(corr - np.eye(8)) < 5.0 / math.sqrt(n))
    # the draw order sim.h documents: x, y, psi, u, v, r, water u, water v from one stream
    first = python_normals(7, 8) * want
    np.testing.assert_allclose(noise[0], first, rtol=1e-6, atol=0)
    # the same seed, the same samples; another seed, others
    np.testing.assert_array_equal(_measurement_noise(lib, sigmas, 7, 50), noise[:50])
    assert not np.any(_measurement_noise(lib, sigmas, 8, 50)[:, 0] == noise[:50, 0])


def test_rudder_never_faster_than_its_rate_and_follows_its_lag(lib: Native) -> None:
    w = lib.ffi.new("auvmpc_sim_world_settings *")
    lib.call("auvmpc_sim_world_settings_default", w)
    rate, tau, h = math.radians(10.0), 0.2, 0.1
    w.rudder_rate, w.rudder_tau = rate, tau
    state = lib.ffi.new("auvmpc_sim_world_state *")
    lib.call("auvmpc_sim_world_start", w, state)
    cmd, out = lib.reals([100.0, 0.0, 0.0]), lib.empty(3)
    lib.call("auvmpc_sim_world_actuate", w, state, cmd, h, out)
    rng = np.random.default_rng(3)
    delivered, model = [0.0], 0.0
    for _ in range(3000):
        target = float(rng.uniform(-0.26, 0.26)) if rng.random() < 0.05 else None
        if target is not None:
            cmd[1] = target
        lib.call("auvmpc_sim_world_actuate", w, state, cmd, h, out)
        # independent: exact lag step then the clamp, in double
        step = (float(cmd[1]) - model) * (1.0 - math.exp(-h / tau))
        model += max(-rate * h, min(rate * h, step))
        delivered.append(float(out[1]))
        assert float(out[1]) == pytest.approx(model, abs=1e-5)
    assert np.max(np.abs(np.diff(delivered))) <= rate * h * (1 + 1e-5)


def _with(table2: dict[str, Any], **fields: Any) -> dict[str, Any]:
    doc = copy.deepcopy(table2)
    doc.update(copy.deepcopy(fields))
    return doc


def _mission(tmp_path: Path, doc: dict[str, Any], name: str = "m.json") -> Any:
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return load_mission(path)


def test_plant_scale_changes_the_steady_speed_as_the_model_predicts(
        lib: Native, tmp_path: Path, table2: dict) -> None:
    doc = _with(table2, plant={"scale": {"D_quad": 1.2, "X_u": 0.8}, "thrust_gain": 0.9})
    mission = _mission(tmp_path, doc)
    plant = world_build.plant_model(lib, mission)
    model = runner.prepare(mission, "los", "default", lib.real).model
    d, xu = float(model.p.D_quad) * 1.2, -float(model.p.X_u) * 0.8
    assert float(plant.p.D_quad) == pytest.approx(d, rel=1e-6)
    assert float(plant.p.m) == float(model.p.m)  # the others untouched
    speed = lib.ffi.new("auvmpc_real *")
    for thrust in (60.0, 127.7, 249.8):
        delivered = 0.9 * thrust
        expected = (-xu + math.sqrt(xu * xu + 4.0 * d * delivered)) / (2.0 * d)
        lib.call("auvmpc_model_steady_surge_speed", plant, delivered, speed)
        assert float(speed[0]) == pytest.approx(expected, rel=1e-4)


def _comparable(run: runner.Run) -> dict[str, np.ndarray]:
    return {k: v for k, v in run.data.items() if k != "step_time_us"}


def test_ideal_world_reproduces_todays_run_exactly(lib: Native, tmp_path: Path,
                                                   table2: dict) -> None:
    today = runner.fly(_mission(tmp_path, table2, "today.json"), "los", "default", lib.real)
    ideal_doc = _with(table2, plant={"model": "c_auv4_surrogate", "scale": {}, "thrust_gain": 1},
                      actuators={"rudder_rate_deg_s": None, "rudder_tau_s": 0,
                                 "thrust_tau_s": 0.0},
                      sensors={"seed": 42, "state_noise": {"position_m": 0.0}},
                      navigation={"filter": "none"})
    prepared = runner.prepare(_mission(tmp_path, ideal_doc, "ideal.json"), "los", "default",
                              lib.real)
    assert prepared.world_settings is not None  # it went through auvmpc_sim_run_world
    ideal = runner.execute(prepared)
    assert today.steps == ideal.steps and today.completed
    for key, value in _comparable(today).items():
        np.testing.assert_array_equal(value, ideal.data[key], err_msg=key)
    assert [a.actual for a in today.arrivals] == [a.actual for a in ideal.arrivals]
    res = report.result(ideal)
    assert res["world"]["ideal"] and res["world"]["sensors"]["seed"] == 42


def test_a_noisy_world_is_the_same_run_for_the_same_seed(lib: Native, tmp_path: Path,
                                                         table2: dict) -> None:
    def fly(seed: int) -> runner.Run:
        doc = _with(table2, duration=300.0,
                    actuators={"rudder_rate_deg_s": 10.0, "rudder_tau_s": 0.2,
                               "thrust_tau_s": 1.0},
                    plant={"scale": {"C_L": 0.85}, "thrust_gain": 0.9},
                    sensors={"seed": seed, "state_noise": {"position_m": 0.5,
                                                           "heading_deg": 0.5}})
        return runner.fly(_mission(tmp_path, doc, f"s{seed}.json"), "los", "default", lib.real)
    a, b, c = fly(5), fly(5), fly(6)
    for key, value in _comparable(a).items():
        np.testing.assert_array_equal(value, b.data[key], err_msg=key)
    assert not np.array_equal(a["inputs"], c["inputs"])
    # the mission report names the world and the new metrics
    text = report.text_report([a])
    assert "World: scale C_L x0.85; thrust gain 0.9; rudder rate 10 deg/s" in text
    assert "seed 5" in text and "straight rms" in text and "overshoot max" in text


RAW_SENSORS = {"position_fix": {"sigma_m": 2.0, "period_s": 1.0, "dropout": 0.1},
               "heading": {"sigma_deg": 0.5, "bias_deg": 0.0}, "yaw_rate": {"sigma_deg_s": 0.2},
               "dvl": {"sigma_m_s": 0.02}}


def test_builtin_filter_flies_raw_sensors_through_the_autopilots_filter(
        lib: Native, tmp_path: Path, table2: dict) -> None:
    """navigation.filter "builtin": the raw sensors go to the autopilot's own navigation filter
    (turned on for the run; the simulator runs none), and the estimate the autopilot steers by
    stays within the fixes' noise of the truth (fixes 2 m per axis at 1 Hz
    with 10 % lost: the estimate's position error below a fix's sigma, its heading error below
    the compass's 0.5 deg rms)."""
    doc = _with(table2, duration=600.0, sensors={"seed": 3, **RAW_SENSORS},
                navigation={"filter": "builtin"})
    prepared = runner.prepare(_mission(tmp_path, doc, "s1.json"), "los", "default", lib.real)
    assert prepared.settings.navigation.enabled == 1
    assert prepared.world_settings.raw_sensors == 1
    assert math.isclose(prepared.world_settings.fix_sigma, 2.0)
    run = runner.execute(prepared, rpm=False)
    assert run.steps == 6000 and run.out_of_bounds == 0 and run.non_finite == 0
    truth, estimate = run["state"].astype(float), run["state_estimate"].astype(float)
    later = run["t"] >= float(run["t"][0]) + 60.0
    position = np.hypot(*(estimate[later, :2] - truth[later, :2]).T)
    heading = np.degrees(world_metrics.wrap(estimate[later, 2] - truth[later, 2]))
    assert float(np.sqrt(np.mean(position ** 2))) < 1.0
    assert float(np.max(position)) < 2.0 * math.sqrt(2.0) * 2.0
    assert float(np.sqrt(np.mean(heading ** 2))) < 0.5
    res = report.result(run)
    assert res["world"]["navigation"]["filter"] == "builtin"
    assert not res["weave"]


def test_controller_navigation_overrides_reach_the_settings(lib: Native, tmp_path: Path,
                                                            table2: dict) -> None:
    doc = _with(table2, controller={"navigation": {"enabled": False, "sigma_position_m": 0.5,
                                                   "sigma_heading_deg": 1.0}})
    prepared = runner.prepare(_mission(tmp_path, doc, "nav.json"), "los", "default", lib.real)
    nav = prepared.settings.navigation
    assert nav.enabled == 0
    assert math.isclose(nav.sigma_position, 0.5, rel_tol=1e-6)
    assert math.isclose(nav.sigma_heading, math.radians(1.0), rel_tol=1e-6)
    default = runner.prepare(_mission(tmp_path, table2, "t2.json"), "los", "default", lib.real)
    paper = runner.prepare(_mission(tmp_path, table2, "t2p.json"), "los", "paper", lib.real)
    assert default.settings.navigation.enabled == 1 and paper.settings.navigation.enabled == 0


# ---- mission checks ----------------------------------------------------------------------------
BAD_WORLDS = [
    ({"plant": {"scale": {"D_quadd": 1.1}}}, "plant.scale.D_quadd", "unknown coefficient"),
    ({"plant": {"scale": {"D_quad": 0.0}}}, "plant.scale.D_quad", "> 0"),
    ({"plant": {"scale": {"bounds": 1.0}}}, "plant.scale.bounds", "unknown coefficient"),
    ({"plant": {"thrust_gain": -1}}, "plant.thrust_gain", "(0, 10]"),
    ({"plant": {"model": "nope"}}, "plant.model", "unknown model"),
    ({"plant": {"mass": 1}}, "plant.mass", "unknown field"),
    ({"actuators": {"rudder_tau_s": -0.1}}, "actuators.rudder_tau_s", ">= 0"),
    ({"actuators": {"thrust_tau_s": 1e6}}, "actuators.thrust_tau_s", "at most"),
    ({"actuators": {"rudder_rate_deg_s": 0}}, "actuators.rudder_rate_deg_s", "null for no"),
    ({"sensors": {"state_noise": {"position_m": -0.5}}}, "sensors.state_noise.position_m",
     ">= 0"),
    ({"sensors": {"state_noise": {"heading": 0.5}}}, "sensors.state_noise.heading",
     "unknown field"),
    ({"sensors": {"seed": -1}}, "sensors.seed", "0..2^64-1"),
    ({"sensors": {"seed": 1.5}}, "sensors.seed", "integer"),
    ({"sensors": {"state_noise": {"position_m": 0.5}, "heading": {"sigma_deg": 0.5}}},
     "sensors", "both"),
    ({"sensors": {"position_fix": {"sigma_m": 2.0, "period_s": 1.0, "dropout": 1.5}}},
     "sensors.position_fix.dropout", "[0, 1]"),
    ({"sensors": {"position_fix": {"sigma_m": 2.0, "period_s": 0.0}}},
     "sensors.position_fix.period_s", "> 0"),
    ({"sensors": {"dvl": {"sigma_m_s": 0.02}}}, "sensors.dvl", "need navigation.filter"),
    ({"navigation": {"filter": "builtin"}}, "navigation.filter", "has none"),
    ({"controller": {"navigation": {"sigma_position_m": 0}}},
     "controller.navigation.sigma_position_m", "(0, 1e+12]"),
    ({"controller": {"navigation": {"enabled": 1}}}, "controller.navigation.enabled",
     "true or false"),
    ({"controller": {"navigation": {"gate": 3}}}, "controller.navigation.gate",
     "unknown field"),
    ({"navigation": {"filter": "kalman"}}, "navigation.filter", "one of"),
]


@pytest.mark.parametrize("fields,where,words", BAD_WORLDS, ids=[b[1] for b in BAD_WORLDS])
def test_bad_world_fields_are_refused_naming_file_field_and_rule(
        tmp_path: Path, table2: dict, fields: dict, where: str, words: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_with(table2, **fields)))
    with pytest.raises(MissionError) as info:
        load_mission(path)
    assert str(info.value).startswith(f"{path}: {where}: "), str(info.value)
    assert words in info.value.rule, str(info.value)


@pytest.mark.parametrize("edit,where,words", [
    (lambda d: d["initial_state"].update(u=50.0), "initial_state.u", "steady speed at full"),
    (lambda d: d["initial_state"].update(v=-9.0), "initial_state.v", "steady speed at full"),
    (lambda d: d.update(controller={"horizon": 1e-6}), "controller.horizon", "control period"),
])
def test_fields_meaningless_for_the_vehicle_are_refused(lib: Native, tmp_path: Path,
                                                        table2: dict, edit: Any, where: str,
                                                        words: str) -> None:
    doc = copy.deepcopy(table2)
    edit(doc)
    mission = _mission(tmp_path, doc)
    with pytest.raises(MissionError) as info:
        runner.prepare(mission, "los", "default", lib.real)
    assert info.value.field == where and words in info.value.rule, str(info.value)


def test_a_mission_without_world_fields_flies_the_ideal_world(lib: Native,
                                                             table2: dict) -> None:
    mission = parse_mission(json.dumps(table2), "t2")
    assert mission.world is not None and not mission.world.given and mission.world.ideal
    assert runner.prepare(mission, "pp", "default", lib.real).world_settings is None


# ---- result fields on known signals ------------------------------------------------------------
class _Run(SimpleNamespace):
    """What world.metrics reads of a runner.Run."""

    def __getitem__(self, key: str) -> np.ndarray:
        return self.data[key]

    def update_mask(self) -> np.ndarray:
        return np.ones(self.data["t"].size, dtype=bool)


def test_result_fields_follow_the_spec_definitions() -> None:
    # legs: 0-300 s north, a 90 deg right turn at 300 s onto a 200 s leg east, a 90 deg left
    # turn at 500 s onto a 100 s leg north. Rudder 2 deg on the first leg, then a 0.5 deg sine.
    dt = 0.1
    t = np.arange(0.0, 600.0, dt)
    n = t.size
    rudder = np.where(t < 300.0, math.radians(2.0), math.radians(0.5) * np.sin(t))
    psi_d = np.where((t >= 300.0) & (t < 500.0), math.pi / 2, 0.0)
    psi = psi_d.copy()
    psi[(t > 305.0) & (t < 315.0)] = math.radians(97.0)   # 7 deg past east, turning right
    psi[(t > 505.0) & (t < 510.0)] = math.radians(-3.0)   # 3 deg past north, turning left
    psi[(t > 320.0) & (t < 330.0)] = math.radians(85.0)   # short of east: not an overshoot
    switched = np.zeros(n, dtype=int)
    switched[[int(round(300 / dt)), int(round(500 / dt))]] = 1
    active = np.where(t < 300.0, 1, np.where(t < 500.0, 2, 3))
    wps = (Waypoint(0, 0, 0), Waypoint(540, 0, 300), Waypoint(540, 360, 500),
           Waypoint(720, 360, 600))
    data = {"t": t, "inputs": np.column_stack([np.zeros(n), rudder, rudder]),
            "state": np.column_stack([np.zeros((n, 2)), psi, np.zeros((n, 3))]),
            "psi_d": psi_d, "switched": switched, "active_waypoint": active,
            "extension_angle": np.zeros(n)}
    run = _Run(data=data, mission=SimpleNamespace(waypoints=wps), sampling_time=dt)
    m = world_metrics.metrics(run)
    # straight parts: from 60 s after each leg's start to its end, legs >= 90 s (all three)
    straight = ((t >= 60) & (t < 300)) | ((t >= 360) & (t < 500)) | (t >= 560)
    want = math.sqrt(np.mean(np.degrees(rudder[straight]) ** 2))
    assert m["rudder"]["straight_rms_deg"] == pytest.approx(want, rel=1e-9)
    assert m["weave"] is (want > 1.0) and m["weave"]
    rate = np.degrees(np.diff(rudder)) / dt
    assert m["rudder"]["rate_rms_deg_s"] == pytest.approx(math.sqrt(np.mean(rate ** 2)),
                                                          rel=1e-9)
    turns = m["heading_overshoot_deg"]["per_turn"]
    assert [x["wp"] for x in turns] == [2, 3]
    assert [round(x["course_change_deg"], 9) for x in turns] == [90.0, -90.0]
    assert turns[0]["overshoot_deg"] == pytest.approx(7.0, abs=1e-9)
    assert turns[1]["overshoot_deg"] == pytest.approx(3.0, abs=1e-9)
    assert m["heading_overshoot_deg"]["max"] == pytest.approx(7.0, abs=1e-9)
    # the path extension's S-curve (100-200 s of the first leg) and the minute after it are
    # commanded zig-zags, not straight running
    run.data["extension_angle"] = np.where((t >= 100.0) & (t < 200.0), 0.3, 0.0)
    back = t[t < 200.0].max() + 60.0  # a minute after the S-curve's last sample
    zigzag = ((t >= 60) & (t < 100)) | ((t >= back) & (t < 300)) | ((t >= 360) & (t < 500)) \
        | (t >= 560)
    want = math.sqrt(np.mean(np.degrees(rudder[zigzag]) ** 2))
    assert world_metrics.metrics(run)["rudder"]["straight_rms_deg"] == pytest.approx(
        want, rel=1e-9)
    run.data["extension_angle"] = np.zeros(n)
    # a turn below 60 deg is not counted; a heading that never passes gives 0
    run.data["state"][:, 2] = np.minimum(psi_d, math.radians(80.0))
    assert world_metrics.metrics(run)["heading_overshoot_deg"]["max"] == 0.0
