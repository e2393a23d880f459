"""The C inputs of a mission's world (:class:`pyharness.world.World`): the plant's
``auvmpc_model`` with the world's scale factors, and the ``auvmpc_sim_world_settings`` of its
actuators and sensors (SI units, radians), for ``auvmpc_sim_run_world``.
"""

from __future__ import annotations

import math
from typing import Any

from pyharness import params
from pyharness.checker import MissionError
from pyharness.mission import Mission
from pyharness.mission_files import model_file
from pyharness.native import AuvmpcError, Native
from pyharness.world import World


# ---- the plant -------------------------------------------------------------------------------
def plant_model(native: Native, mission: Mission) -> Any:
    """The plant's ``auvmpc_model *``: the world's plant model (default: the mission's) with
    the scale factors applied to its parameters before ``auvmpc_model_init``."""
    world = mission.world if mission.world is not None else World()
    source = world.plant_model if world.plant_model is not None else mission.model
    where = "plant.model" if world.plant_model is not None else "model"
    try:
        fields = params.struct_fields(native, model_file(source) if isinstance(source, str)
                                      else source)
        for name, factor in world.scale.items():
            fields[name] *= factor
        model = native.ffi.new("auvmpc_model *")
        native.call("auvmpc_model_init", model, native.ffi.new("auvmpc_model_params *", fields))
    except params.ParameterError as exc:
        raise MissionError(mission.file, *exc.in_mission(where)) from None
    except AuvmpcError as exc:
        raise MissionError(mission.file, "plant.scale" if world.scale else where,
                           f"plant rejected by the library ({exc.status_name})") from None
    return model


def world_settings(native: Native, world: World) -> Any:
    """``auvmpc_sim_world_settings *`` of @p world (SI units, radians)."""
    w = native.ffi.new("auvmpc_sim_world_settings *")
    native.call("auvmpc_sim_world_settings_default", w)
    deg = math.pi / 180.0
    w.thrust_gain = world.thrust_gain
    w.rudder_rate = 0.0 if world.rudder_rate_deg_s is None else world.rudder_rate_deg_s * deg
    w.rudder_tau = world.rudder_tau_s
    w.thrust_tau = world.thrust_tau_s
    n = world.state_noise
    w.noise_position = n.get("position_m", 0.0)
    w.noise_heading = n.get("heading_deg", 0.0) * deg
    w.noise_velocity = n.get("velocity_m_s", 0.0)
    w.noise_yaw_rate = n.get("yaw_rate_deg_s", 0.0) * deg
    if world.raw:
        raw = world.raw
        fix = raw.get("position_fix", {})
        w.fix_sigma = fix.get("sigma_m", 0.0)
        w.fix_period = fix.get("period_s", 1.0)
        w.fix_dropout = fix.get("dropout", 0.0)
        w.heading_sigma = raw.get("heading", {}).get("sigma_deg", 0.0) * deg
        w.heading_bias = raw.get("heading", {}).get("bias_deg", 0.0) * deg
        w.gyro_sigma = raw.get("yaw_rate", {}).get("sigma_deg_s", 0.0) * deg
        w.dvl_sigma = raw.get("dvl", {}).get("sigma_m_s", 0.0)
        w.raw_sensors = 1
    w.seed = world.seed
    return w
