"""The floor a chair variant drives on: friction, patches, slope, bumps and roughness.

All of it is added to an ``MjSpec`` of ``scene.xml``; nothing here edits XML. Floor geoms carry
``priority`` 1, so their friction (not the tyre's) governs each contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from odometry.errors import ConfigError

if TYPE_CHECKING:
    from wheelchair_sim.model import ChairVariant

#: Thickness a floor patch stands above the floor [m]: a mat, so the tyre touches only it.
PATCH_HEIGHT_M = 0.001
#: Half side of the square a rough floor covers, centred on the origin [m].
ROUGH_HALF_SIZE_M = 10.0
#: Grid spacing of a rough floor's height field [m].
ROUGH_CELL_M = 0.05
#: Torsional and rolling friction of every floor geom (unused with condim 3) [m].
_SPIN_ROLL = (0.005, 0.0001)


def _check(owner: str, name: str, value: float, low: float, high: float = math.inf) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{owner}.{name} must be a finite number, got {value!r}")
    if not low <= value <= high:
        raise ConfigError(f"{owner}.{name} must be within [{low}, {high}], got {value!r}")


@dataclass(frozen=True, slots=True)
class FloorPatch:
    """A rectangle of another floor (wet tile, ice, carpet), 1 mm proud of the floor.

    Attributes:
        x_min_m: Rear edge [m] (odom frame).
        x_max_m: Front edge [m].
        y_min_m: Right edge [m].
        y_max_m: Left edge [m].
        friction: Sliding friction coefficient of the patch [-].
    """

    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float
    friction: float

    def __post_init__(self) -> None:
        for name in ("x_min_m", "x_max_m", "y_min_m", "y_max_m"):
            _check("patch", name, getattr(self, name), -1e3, 1e3)
        _check("patch", "friction", self.friction, 0.0)
        if self.x_max_m <= self.x_min_m:
            raise ConfigError(f"patch.x_max_m must exceed x_min_m, got {self.x_max_m!r}")
        if self.y_max_m <= self.y_min_m:
            raise ConfigError(f"patch.y_max_m must exceed y_min_m, got {self.y_max_m!r}")


@dataclass(frozen=True, slots=True)
class Bump:
    """A door sill (``"sill"``, a box) or a rounded bump (``"round"``, a circular segment).

    It lies across the floor along y, centred at ``(x_m, y_m)``.

    Attributes:
        x_m: Position of its centre line [m].
        height_m: Height above the floor [m].
        depth_m: Extent along x [m].
        shape: ``"sill"`` or ``"round"``.
        y_m: Centre along y [m].
        length_m: Extent along y [m].
    """

    x_m: float
    height_m: float
    depth_m: float = 0.05
    shape: str = "sill"
    y_m: float = 0.0
    length_m: float = 3.0

    def __post_init__(self) -> None:
        _check("bump", "x_m", self.x_m, -1e3, 1e3)
        _check("bump", "y_m", self.y_m, -1e3, 1e3)
        _check("bump", "height_m", self.height_m, 1e-4, 0.1)
        _check("bump", "depth_m", self.depth_m, 1e-3, 2.0)
        _check("bump", "length_m", self.length_m, 1e-2, 1e3)
        if self.shape not in ("sill", "round"):
            raise ConfigError(f"bump.shape must be 'sill' or 'round', got {self.shape!r}")


def apply_floor(spec: mujoco.MjSpec, variant: ChairVariant) -> None:
    """Set the floor's friction and add the variant's slope, patches, bumps and roughness.

    Args:
        spec: Spec of ``scene.xml``, edited in place.
        variant: The chair variant.
    """
    floor = spec.geom("floor")
    floor.friction = [variant.floor_friction, *_SPIN_ROLL]
    # A slope tilts gravity instead of the floor, so patches and bumps lie on the slope and
    # the odom frame is the slope's frame.
    g = float(np.linalg.norm(spec.option.gravity))
    spec.option.gravity = [-g * math.sin(variant.slope_rad), 0.0, -g * math.cos(variant.slope_rad)]
    world = spec.worldbody
    for i, patch in enumerate(variant.patches):
        world.add_geom(
            name=f"patch_{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[(patch.x_min_m + patch.x_max_m) / 2, (patch.y_min_m + patch.y_max_m) / 2, 0.0],
            size=[
                (patch.x_max_m - patch.x_min_m) / 2,
                (patch.y_max_m - patch.y_min_m) / 2,
                PATCH_HEIGHT_M,
            ],
            friction=[patch.friction, *_SPIN_ROLL],
            priority=1,
            condim=3,
            rgba=[0.5, 0.7, 0.9, 1.0],
        )
    for i, bump in enumerate(variant.bumps):
        _add_bump(world, f"bump_{i}", bump, variant.floor_friction)
    if variant.roughness_m > 0.0:
        _add_rough_floor(spec, variant)


def _add_bump(world: mujoco.MjsBody, name: str, bump: Bump, friction: float) -> None:
    common = {
        "name": name,
        "priority": 1,
        "condim": 3,
        "friction": [friction, *_SPIN_ROLL],
        "rgba": [0.6, 0.5, 0.4, 1.0],
    }
    if bump.shape == "sill":
        world.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[bump.x_m, bump.y_m, bump.height_m / 2],
            size=[bump.depth_m / 2, bump.length_m / 2, bump.height_m / 2],
            **common,
        )
        return
    # Circular segment of height h and chord w: R = (h^2 + (w/2)^2) / (2 h), centre h - R.
    h, half_w = bump.height_m, bump.depth_m / 2
    radius = (h * h + half_w * half_w) / (2 * h)
    world.add_geom(
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        pos=[bump.x_m, bump.y_m, h - radius],
        quat=[math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0],
        size=[radius, bump.length_m / 2, 0.0],
        **common,
    )


def _add_rough_floor(spec: mujoco.MjSpec, variant: ChairVariant) -> None:
    """Replace the flat floor near the origin by a height field of the given RMS height."""
    n = round(2 * ROUGH_HALF_SIZE_M / ROUGH_CELL_M) + 1
    rng = np.random.default_rng(variant.roughness_seed)
    heights = rng.standard_normal((n, n))
    # A 3 x 3 box filter gives the bumps a correlation length of about three cells (15 cm),
    # so the floor undulates under a tyre instead of being white noise.
    padded = np.pad(heights, 1, mode="wrap")
    smooth = sum(padded[i : i + n, j : j + n] for i in range(3) for j in range(3)) / 9.0
    smooth = (smooth - smooth.mean()) * (variant.roughness_m / smooth.std())
    low, high = float(smooth.min()), float(smooth.max())
    spec.add_hfield(
        name="rough",
        nrow=n,
        ncol=n,
        size=[ROUGH_HALF_SIZE_M, ROUGH_HALF_SIZE_M, high - low, 0.05],
        userdata=((smooth - low) / (high - low)).astype(np.float32).ravel().tolist(),
    )
    spec.worldbody.add_geom(
        name="rough_floor",
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname="rough",
        pos=[0.0, 0.0, low],
        priority=1,
        condim=3,
        friction=[variant.floor_friction, *_SPIN_ROLL],
        rgba=[0.4, 0.45, 0.5, 1.0],
    )
    # The flat floor stays as a catch beyond the height field, below its lowest point.
    spec.geom("floor").pos = [0.0, 0.0, low - 0.001]
