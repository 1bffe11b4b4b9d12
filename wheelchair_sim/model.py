"""The chair's MuJoCo model and its variants, edited through MjSpec (never by editing XML).

``models/wheelchair/scene.xml`` is the nominal chair on a flat floor. A :class:`ChairVariant`
describes what differs in one experiment (occupant, wheel diameters, tyre width, floor, slope,
obstacles, a stand) and :func:`build_spec` applies it. Floor features are built by
:mod:`wheelchair_sim.physics_floor`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, fields

import mujoco
import numpy as np

from odometry.errors import ConfigError
from odometry.geometry import WHEEL_RADIUS_M, WHEEL_SEPARATION_M
from wheelchair_sim import physics_floor
from wheelchair_sim.paths import models_dir
from wheelchair_sim.physics_floor import Bump, FloorPatch

__all__ = [
    "CHAIR_MASS_KG",
    "Bump",
    "ChairVariant",
    "FloorPatch",
    "build_model",
    "build_spec",
    "scene_path",
]

#: The paper's chair mass without occupant [kg].
CHAIR_MASS_KG = 62.0
#: Standard gravity [m/s^2].
GRAVITY_M_S2 = 9.81
#: Rolling-resistance coefficient of the drive tyres on a hard floor [-] (README).
DRIVE_ROLLING_COEFF = 0.015
#: Rolling-resistance coefficient of the caster tyres [-].
CASTER_ROLLING_COEFF = 0.02
#: Bearing and seal friction of a hub motor [N m], the only drag left on the stand.
DRIVE_BEARING_FRICTION_NM = 0.2
#: Bearing friction of a caster wheel [N m].
CASTER_BEARING_FRICTION_NM = 0.005
#: Caster tyre radius [m].
CASTER_RADIUS_M = 0.075
#: Height the stand lifts the drive wheels off the floor [m].
STAND_LIFT_M = 0.05


@dataclass(frozen=True, slots=True)
class ChairVariant:
    """What one experiment changes about the chair and its floor; validated on construction.

    Attributes:
        occupant_mass_kg: Occupant mass [kg]; 0 for an empty chair.
        occupant_com_m: Occupant centre of mass in the chassis frame [m], (x forward, y left,
            z up) from the drive-axle centre; the default sits 0.15 m ahead of the axle.
        left_wheel_diameter_m: True left drive-wheel diameter [m] (drift source).
        right_wheel_diameter_m: True right drive-wheel diameter [m].
        nominal_wheel_diameter_m: Diameter the odometry and controller assume [m].
        wheel_separation_m: Distance between the tyre mid-planes [m] (an assumption).
        tyre_width_m: Width of the tyre's contact across the tread [m]; sets turning scrub.
        floor_friction: Sliding friction coefficient of the floor [-].
        patches: Rectangles of another floor (e.g. a wet tile or ice), each with its friction.
        slope_rad: Floor inclination [rad], rising towards +x of the odom frame.
        bumps: Door sills and rounded bumps lying across the floor.
        roughness_m: RMS height of a rough floor [m]; 0 for a flat floor.
        roughness_seed: Seed of the rough floor's heights.
        on_stand: Chassis fixed on a stand with both drive wheels free in the air.
    """

    occupant_mass_kg: float = 80.0
    occupant_com_m: tuple[float, float, float] = (0.15, 0.0, 0.45)
    left_wheel_diameter_m: float = 2 * WHEEL_RADIUS_M
    right_wheel_diameter_m: float = 2 * WHEEL_RADIUS_M
    nominal_wheel_diameter_m: float = 2 * WHEEL_RADIUS_M
    wheel_separation_m: float = WHEEL_SEPARATION_M
    tyre_width_m: float = 0.02
    floor_friction: float = 0.8
    patches: tuple[FloorPatch, ...] = field(default_factory=tuple)
    slope_rad: float = 0.0
    bumps: tuple[Bump, ...] = field(default_factory=tuple)
    roughness_m: float = 0.0
    roughness_seed: int = 0
    on_stand: bool = False

    def __post_init__(self) -> None:
        # Scenario files give lists and tables: accept them as tuples and records.
        object.__setattr__(self, "occupant_com_m", _floats("occupant_com_m", self.occupant_com_m))
        object.__setattr__(self, "patches", _records("patches", self.patches, FloorPatch))
        object.__setattr__(self, "bumps", _records("bumps", self.bumps, Bump))
        for f in fields(self):
            if f.type == "float":
                _finite(f.name, getattr(self, f.name))
        seed = self.roughness_seed
        if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
            raise ConfigError(f"variant.roughness_seed must be a whole number >= 0, got {seed!r}")
        _at_least("occupant_mass_kg", self.occupant_mass_kg, 0.0)
        if self.occupant_mass_kg > 250.0:
            raise ConfigError(
                f"variant.occupant_mass_kg must be at most 250, got {self.occupant_mass_kg}"
            )
        if len(self.occupant_com_m) != 3 or not all(math.isfinite(c) for c in self.occupant_com_m):
            raise ConfigError(
                "variant.occupant_com_m must be three finite numbers [m], "
                f"got {self.occupant_com_m!r}"
            )
        for name in ("left_wheel_diameter_m", "right_wheel_diameter_m", "nominal_wheel_diameter_m"):
            _within(name, getattr(self, name), 0.1, 0.8)
        _within("wheel_separation_m", self.wheel_separation_m, 0.3, 1.0)
        _within("tyre_width_m", self.tyre_width_m, 1e-4, 0.1)
        _at_least("floor_friction", self.floor_friction, 0.0)
        _within("slope_rad", self.slope_rad, -0.35, 0.35)
        _within("roughness_m", self.roughness_m, 0.0, 0.03)
        if not isinstance(self.on_stand, bool):
            raise ConfigError(f"variant.on_stand must be true or false, got {self.on_stand!r}")

    @property
    def left_radius_m(self) -> float:
        """True left drive-wheel radius [m]."""
        return self.left_wheel_diameter_m / 2.0

    @property
    def right_radius_m(self) -> float:
        """True right drive-wheel radius [m]."""
        return self.right_wheel_diameter_m / 2.0


def _floats(name: str, value: object) -> tuple:
    if not isinstance(value, list | tuple):
        raise ConfigError(f"variant.{name} must be a list of numbers, got {value!r}")
    if any(isinstance(v, bool) or not isinstance(v, int | float) for v in value):
        raise ConfigError(f"variant.{name} must be a list of numbers, got {value!r}")
    return tuple(float(v) for v in value)


def _records(name: str, value: object, kind: type) -> tuple:
    if not isinstance(value, list | tuple):
        raise ConfigError(f"variant.{name} must be a list, got {value!r}")
    out = []
    for i, item in enumerate(value):
        if isinstance(item, dict):
            try:
                item = kind(**item)
            except TypeError as exc:
                raise ConfigError(f"variant.{name}[{i}]: {exc}") from None
        if not isinstance(item, kind):
            raise ConfigError(f"variant.{name}[{i}] must be a {kind.__name__}, got {item!r}")
        out.append(item)
    return tuple(out)


def _finite(name: str, value: object) -> None:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ConfigError(f"variant.{name} must be a finite number, got {value!r}")


def _at_least(name: str, value: float, low: float) -> None:
    if value < low:
        raise ConfigError(f"variant.{name} must be at least {low}, got {value!r}")


def _within(name: str, value: float, low: float, high: float) -> None:
    if not low <= value <= high:
        raise ConfigError(f"variant.{name} must be within [{low}, {high}], got {value!r}")


def scene_path(name: str = "scene.xml") -> str:
    """Path of a scene file in ``models/wheelchair/`` [str]."""
    path = models_dir() / "wheelchair" / name
    if not path.is_file():
        raise ConfigError(f"model file {path} not found")
    return str(path)


def build_spec(variant: ChairVariant | None = None) -> mujoco.MjSpec:
    """The scene with a variant applied, as an editable spec.

    Args:
        variant: What differs from the nominal chair; ``None`` for the nominal chair.

    Returns:
        The spec; ``spec.compile()`` gives the model.
    """
    variant = variant or ChairVariant()
    spec = mujoco.MjSpec.from_file(scene_path())
    _apply_occupant(spec, variant)
    _apply_wheels(spec, variant)
    physics_floor.apply_floor(spec, variant)
    if variant.on_stand:
        # The stand holds the chassis rigidly: without the free joint the chassis is welded
        # to the world, the wheels spin in the air and the casters hang.
        spec.delete(spec.joint("root"))
        spec.body("chassis").pos = [0.0, 0.0, _axle_height(variant) + STAND_LIFT_M]
        key = spec.key("home")
        key.qpos = list(key.qpos)[7:]
    _apply_rolling_resistance(spec, variant)
    return spec


def build_model(variant: ChairVariant | None = None) -> mujoco.MjModel:
    """The compiled model of the scene with a variant applied.

    Args:
        variant: What differs from the nominal chair; ``None`` for the nominal chair.

    Returns:
        The compiled model.
    """
    return build_spec(variant).compile()


def _axle_height(variant: ChairVariant) -> float:
    return (variant.left_radius_m + variant.right_radius_m) / 2.0


def _apply_occupant(spec: mujoco.MjSpec, variant: ChairVariant) -> None:
    body = spec.body("occupant")
    body.pos = list(variant.occupant_com_m)
    mass = variant.occupant_mass_kg
    # A seated adult as a 0.45 x 0.4 x 0.8 m block of uniform density: I = m (a^2 + b^2) / 12.
    dims = np.array([0.45, 0.40, 0.80])
    body.mass = mass
    body.inertia = [
        mass * (dims[1] ** 2 + dims[2] ** 2) / 12.0,
        mass * (dims[0] ** 2 + dims[2] ** 2) / 12.0,
        mass * (dims[0] ** 2 + dims[1] ** 2) / 12.0,
    ]


def _apply_wheels(spec: mujoco.MjSpec, variant: ChairVariant) -> None:
    axle = _axle_height(variant)
    spec.body("chassis").pos = [0.0, 0.0, axle]
    half_track = variant.wheel_separation_m / 2.0
    for side, sign, radius in (
        ("left", 1.0, variant.left_radius_m),
        ("right", -1.0, variant.right_radius_m),
    ):
        spec.body(f"{side}_wheel").pos = [0.0, sign * half_track, 0.0]
        tyre = spec.geom(f"{side}_tyre")
        tyre.size = [radius, variant.tyre_width_m / 2.0, 0.0]
        # Casters hang so that they touch the floor when the chassis is level at axle height.
        spec.body(f"{side}_fork").pos[2] = CASTER_RADIUS_M - axle
    spec.key("home").qpos[2] = axle


def _apply_rolling_resistance(spec: mujoco.MjSpec, variant: ChairVariant) -> None:
    """Rolling resistance as joint friction: tau = Crr * N * r per wheel, from the static load."""
    if variant.on_stand:
        drive_n = caster_n = 0.0
    else:
        model = spec.compile()
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        chassis = model.body("chassis").id
        total = float(model.body_subtreemass[chassis])
        com_x = float(data.subtree_com[chassis][0] - data.xpos[chassis][0])
        # Static moment balance about the drive contact line; casters touch at the swivel
        # axis minus the trail.
        caster_x = float(spec.body("left_fork").pos[0] + spec.body("left_caster").pos[0])
        caster_share = min(max(com_x / caster_x, 0.0), 1.0)
        weight = total * GRAVITY_M_S2 * math.cos(variant.slope_rad)
        drive_n = weight * (1.0 - caster_share) / 2.0
        caster_n = weight * caster_share / 2.0
    for side, radius in (("left", variant.left_radius_m), ("right", variant.right_radius_m)):
        spec.joint(f"{side}_wheel").frictionloss = (
            DRIVE_BEARING_FRICTION_NM + DRIVE_ROLLING_COEFF * drive_n * radius
        )
        spec.joint(f"{side}_caster").frictionloss = (
            CASTER_BEARING_FRICTION_NM + CASTER_ROLLING_COEFF * caster_n * CASTER_RADIUS_M
        )
