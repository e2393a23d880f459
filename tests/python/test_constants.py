"""pyharness.constants: the macro values the build wrote (tools/constants_json.c) are the ones
the loaded library was compiled with, wherever the library makes them observable: the lengths
of the arrays they size, the defaults its *_settings_default functions fill in, and the bounds
its validators enforce."""

from __future__ import annotations

import numpy as np

from pyharness import constants, guidance, mission, solver
from pyharness.native import Native


def _length(lib: Native, struct: str, member: str) -> int:
    return int(dict(lib.ffi.typeof(struct).fields)[member].type.length)


def _as_real(lib: Native, value: float) -> float:
    return float(lib.np_dtype(value))


def test_the_file_is_of_the_library_s_real_type(lib: Native) -> None:
    c = constants.load(lib.real)
    assert c.real_type == lib.real
    assert c.integer("AUVMPC_USE_FLOAT") == (1 if lib.real == "float" else 0)
    assert c.real("AUVMPC_EPS") == float(np.finfo(lib.np_dtype).eps)


def test_sizes_equal_the_struct_layout(lib: Native) -> None:
    c = constants.load(lib.real)
    assert c.integer("AUVMPC_N_MAX") == _length(lib, "auvmpc_cgmres_work", "points")
    assert c.integer("AUVMPC_GMRES_DIM_MAX") == _length(lib, "auvmpc_cgmres_solution", "u")
    assert c.integer("AUVMPC_KMAX_MAX") == _length(lib, "auvmpc_gmres_workspace", "givens_cos")
    assert c.integer("AUVMPC_WAYPOINTS_MAX") == _length(lib, "auvmpc_guidance_manager",
                                                        "waypoints")
    sizes = solver.limits(lib)
    assert (sizes["N_MAX"], sizes["KMAX_MAX"], sizes["GMRES_DIM_MAX"]) == (
        c.integer("AUVMPC_N_MAX"), c.integer("AUVMPC_KMAX_MAX"),
        c.integer("AUVMPC_GMRES_DIM_MAX"))


def test_mission_limits_come_from_the_constants(lib: Native) -> None:
    c = constants.load(lib.real)
    limits = mission.library_limits(lib)
    assert limits == mission.Limits(waypoints_max=c.integer("AUVMPC_WAYPOINTS_MAX"),
                                    horizon_steps_max=c.integer("AUVMPC_N_MAX"),
                                    kmax_max=c.integer("AUVMPC_KMAX_MAX"))
    double = constants.load("double")
    assert mission.Limits().kmax_max == double.integer("AUVMPC_KMAX_MAX")


def test_defaults_equal_the_settings_default_functions(lib: Native) -> None:
    c = constants.load(lib.real)
    g = guidance.guidance_settings(lib)
    assert float(g.lookahead) == c.real("AUVMPC_GUIDANCE_LOOKAHEAD_DEFAULT")
    assert float(g.min_speed) == c.real("AUVMPC_GUIDANCE_MIN_SPEED_DEFAULT")
    for preset in constants.PRESET_CONSTANTS:
        s = guidance.schedule_settings(lib, preset)
        assert float(s.period) == c.real("AUVMPC_SCHEDULE_PERIOD_DEFAULT")
        assert float(s.min_surge_speed) == c.real("AUVMPC_SCHEDULE_MIN_SPEED_DEFAULT")
        for law in constants.GUIDANCE_LAW_CONSTANTS:
            settings = lib.ffi.new("auvmpc_autopilot_settings *")
            lib.call("auvmpc_autopilot_settings_default",
                     getattr(lib.lib, constants.PRESET_CONSTANTS[preset]),
                     getattr(lib.lib, constants.GUIDANCE_LAW_CONSTANTS[law]), settings)
            assert float(settings.acceptance_radius) == c.real(
                "AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT")
            assert float(settings.estimator.time_constant) == c.real(
                "AUVMPC_ESTIMATOR_TIME_CONSTANT_DEFAULT")
    manager = guidance.WaypointManager(lib, [[0.0, 0.0, 0.0], [100.0, 0.0, 60.0]])
    assert manager.acceptance_radius == c.real("AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT")


def _schedule_status(lib: Native, **fields: float) -> str:
    settings = guidance.schedule_settings(lib, dict(fields))
    return lib.status_name(lib.status("auvmpc_schedule_settings_validate", settings, lib.ffi.NULL))


def test_bounds_equal_the_validators(lib: Native) -> None:
    c = constants.load(lib.real)
    span, speed = c.real("AUVMPC_SCHEDULE_SPAN_MAX"), c.real("AUVMPC_SCHEDULE_SPEED_MAX")
    above = (lambda v: float(np.nextafter(lib.np_dtype(v), lib.np_dtype(np.inf))))
    assert _schedule_status(lib, period=span) == "ok"
    assert _schedule_status(lib, period=above(span)) != "ok"
    assert _schedule_status(lib, min_surge_speed=speed) == "ok"
    assert _schedule_status(lib, min_surge_speed=above(speed)) != "ok"
    steps, halvings = (c.integer("AUVMPC_SCHEDULE_RK4_STEPS_MAX"),
                       c.integer("AUVMPC_SCHEDULE_BISECTIONS_MAX"))
    assert _schedule_status(lib, rk4_steps=steps) == "ok"
    assert _schedule_status(lib, rk4_steps=steps + 1) != "ok"
    assert _schedule_status(lib, bisection_iterations=halvings) == "ok"
    assert _schedule_status(lib, bisection_iterations=halvings + 1) != "ok"


def test_module_attributes_are_the_double_build_s(lib: Native) -> None:
    double = constants.load("double")
    assert guidance.SPAN_MAX == double.real("AUVMPC_SCHEDULE_SPAN_MAX")
    assert guidance.SPEED_MAX == double.real("AUVMPC_SCHEDULE_SPEED_MAX")
    assert guidance.LOOKAHEAD_DEFAULT == double.real("AUVMPC_GUIDANCE_LOOKAHEAD_DEFAULT")
    assert mission.default_acceptance_radius() == double.real(
        "AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT")
    assert solver.SATURATED_BITS == tuple(double.integer(f"AUVMPC_CGMRES_SATURATED_{name}")
                                          for name in ("FT", "D2", "D4"))
    assert _as_real(lib, guidance.MIN_SPEED_DEFAULT) == constants.load(lib.real).real(
        "AUVMPC_GUIDANCE_MIN_SPEED_DEFAULT")


def test_mission_weight_shapes_equal_the_c_struct(lib: Native) -> None:
    """The key table's controller.weights (the file format's shape, not a macro) must stay
    the shape of auvmpc_cgmres_weights."""
    from pyharness import fields as key_table
    rows = {row.key.split(".")[1]: row.size for row in key_table.CONTROLLER
            if row.key.startswith("weights.")}
    fields = dict(lib.ffi.typeof("auvmpc_cgmres_weights").fields)
    assert set(fields) == set(rows)
    for name, size in rows.items():
        ctype = fields[name].type
        assert (ctype.length if ctype.kind == "array" else None) == size