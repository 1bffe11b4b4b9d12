"""What the twin reports about the chair: limits of its controller, ground truth, wheel slip."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import mujoco
import numpy as np

from odometry.errors import ConfigError
from odometry.geometry import WHEEL_RADIUS_M, ChairGeometry

#: No-load wheel speed of the hub motors at 24 V [rad/s] (140 rpm, model README).
NO_LOAD_RAD_S = 140.0 * 2.0 * math.pi / 60.0
#: Rated wheel speed of the hub motors [rad/s] (paper: 106 rpm at 150 W).
RATED_RAD_S = 106.0 * 2.0 * math.pi / 60.0
#: The chair's top speed [m/s]: the rated 106 rpm on the 0.15 m wheel, 1.665 m/s = 6.0 km/h.
TOP_SPEED_M_S = RATED_RAD_S * WHEEL_RADIUS_M


@dataclass(frozen=True, slots=True)
class ChairLimits:
    """Limits of the chair's controller, like a real chair's joystick module.

    The twist limits apply to ``ChairTwin.command_twist`` (joystick, navigation), the wheel
    limit to it and to ``ChairTwin.command_wheels``. The defaults are an indoor speed setting
    (1.2 m/s, an assumption, used by the scenarios and the Gymnasium env);
    :data:`TOP_SPEED_LIMITS` is the highest setting, the chair's top speed: the motors' rated
    106 rpm, 1.665 m/s = 6.0 km/h, the fastest they hold up to their rated torque, i.e. up a
    1:12 ramp (model README, "Top speed"). Direct wheel commands may go up to the no-load
    speed, as the paper's tachometer sweep did (137 rpm, Table I).

    Attributes:
        max_forward_m_s: Highest commanded forward speed [m/s].
        max_reverse_m_s: Highest commanded reverse speed [m/s].
        max_yaw_rate_rad_s: Highest commanded yaw rate [rad/s] (90 deg/s).
        max_accel_m_s2: Setpoint ramp of each wheel, as rim acceleration [m/s^2].
        max_wheel_rad_s: Highest wheel-speed command [rad/s]; the motors' no-load speed.
        brake_engage_rad_s: Wheels slower than this count as stopped for the brake [rad/s].
    """

    max_forward_m_s: float = 1.2
    max_reverse_m_s: float = 0.6
    max_yaw_rate_rad_s: float = math.pi / 2
    max_accel_m_s2: float = 1.0
    max_wheel_rad_s: float = NO_LOAD_RAD_S
    brake_engage_rad_s: float = 0.3

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ConfigError(f"limits.{f.name} must be a number, got {value!r}")
            if not math.isfinite(value) or value <= 0:
                raise ConfigError(f"limits.{f.name} must be positive and finite, got {value!r}")


#: The controller at its highest speed setting: forward up to the top speed, 1.665 m/s.
TOP_SPEED_LIMITS = ChairLimits(max_forward_m_s=TOP_SPEED_M_S)


@dataclass(frozen=True, slots=True)
class TruthState:
    """Ground truth of ``base_link`` in the odom frame.

    Attributes:
        t: Simulated time since reset [s].
        x: Position forward of the start frame [m].
        y: Position left of the start frame [m].
        heading: Yaw [rad], counter-clockwise positive, in (-pi, pi].
        v: Forward speed [m/s].
        omega: Yaw rate [rad/s].
    """

    t: float
    x: float
    y: float
    heading: float
    v: float
    omega: float


def _pose(model: mujoco.MjModel, data: mujoco.MjData, free: int) -> tuple[np.ndarray, np.ndarray]:
    """Chassis origin and rotation matrix from qpos (current even right after mj_step)."""
    if free < 0:
        body = model.body("chassis").id
        return data.xpos[body].copy(), data.xmat[body].reshape(3, 3).copy()
    adr = int(model.jnt_qposadr[free])
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, data.qpos[adr + 3 : adr + 7])
    return data.qpos[adr : adr + 3].copy(), rot.reshape(3, 3)


def read_truth(model: mujoco.MjModel, data: mujoco.MjData, free: int, t: float) -> TruthState:
    """Ground truth at ``base_link``, the ground point under the drive-axle centre.

    Args:
        model: The chair's model.
        data: Its data.
        free: Id of the chassis free joint, or -1 on the stand.
        t: Time to stamp [s].
    """
    pos, rot = _pose(model, data, free)
    # base_link is the axle centre pushed down the chassis z axis by the wheel radius.
    radius = float(model.geom("left_tyre").size[0] + model.geom("right_tyre").size[0]) / 2.0
    base = pos - rot[:, 2] * radius
    heading = math.atan2(rot[1, 0], rot[0, 0])
    if free < 0:
        return TruthState(t, float(base[0]), float(base[1]), heading, 0.0, 0.0)
    vadr = int(model.jnt_dofadr[free])
    lin = data.qvel[vadr : vadr + 3]
    ang_world = rot @ data.qvel[vadr + 3 : vadr + 6]
    forward = np.array([math.cos(heading), math.sin(heading), 0.0])
    return TruthState(
        t, float(base[0]), float(base[1]), heading, float(lin @ forward), float(ang_world[2])
    )


def slip_ratios(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    free: int,
    geometry: ChairGeometry,
    wheel_speeds: tuple[float, float],
) -> tuple[float, float]:
    """Longitudinal slip (rim speed - hub speed) / max(|rim|, |hub|) of each drive wheel [-].

    Args:
        model: The chair's model.
        data: Its data.
        free: Id of the chassis free joint, or -1 on the stand (slip is then 0).
        geometry: True wheel radii and separation.
        wheel_speeds: Wheel angular speeds (left, right) [rad/s].
    """
    if free < 0:
        return 0.0, 0.0
    _, rot = _pose(model, data, free)
    vadr = int(model.jnt_dofadr[free])
    lin = data.qvel[vadr : vadr + 3]
    ang_body = data.qvel[vadr + 3 : vadr + 6]
    out = []
    for sign, speed, radius in (
        (1.0, wheel_speeds[0], geometry.left_radius_m),
        (-1.0, wheel_speeds[1], geometry.right_radius_m),
    ):
        offset = np.array([0.0, sign * geometry.wheel_separation_m / 2.0, 0.0])
        hub = lin + rot @ np.cross(ang_body, offset)
        hub_speed = float(hub @ rot[:, 0])
        rim = speed * radius
        scale = max(abs(rim), abs(hub_speed))
        out.append((rim - hub_speed) / scale if scale > 1e-3 else 0.0)
    return out[0], out[1]
