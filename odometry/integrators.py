"""Pose integration of one odometry step: Euler (paper eq. 5), midpoint and exact arc.

A step moves the chair by a travelled distance ``ds`` [m] along its heading while the heading
turns by ``dtheta`` [rad]. The three methods differ only in the heading they move along:

- ``euler``: the starting heading, exactly as paper eq. (5). On an arc it cuts the corner: the
  chord of a step is displaced sideways by about ``ds * dtheta / 2`` [m].
- ``midpoint``: the heading half-way through the step; second-order accurate.
- ``exact_arc``: the circular arc the chair really drives at constant wheel speeds; below
  ``small_angle_rad`` the arc radius ``ds / dtheta`` is ill-conditioned, so it falls back to the
  midpoint step (whose error there is ``ds * dtheta**2 / 24`` [m], far below a count).

Each method exists as a scalar step (the streaming estimator) and as a vectorised integration
over whole arrays (the batch estimator); both apply the same floating-point operations in the
same order, so the two estimators agree to rounding.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from odometry.errors import ConfigError

METHODS = ("euler", "midpoint", "exact_arc")

#: Default heading change below which the exact arc falls back to the midpoint step [rad].
SMALL_ANGLE_RAD = 1e-6

StepFn = Callable[[float, float, float, float, float, float], tuple[float, float]]


def euler_step(
    x: float, y: float, theta: float, ds: float, dtheta: float, small_angle_rad: float = 0.0
) -> tuple[float, float]:
    """Position after one paper eq. (5) step: move ``ds`` along the starting heading.

    Args:
        x: Start x [m].
        y: Start y [m].
        theta: Start heading [rad], counter-clockwise from x.
        ds: Distance travelled by the axle midpoint [m].
        dtheta: Heading change over the step [rad] (unused: Euler moves along ``theta``).
        small_angle_rad: Unused; present so every step has the same signature.

    Returns:
        ``(x, y)`` at the end of the step [m]; the new heading is ``theta + dtheta``.
    """
    return x + ds * math.cos(theta), y + ds * math.sin(theta)


def midpoint_step(
    x: float, y: float, theta: float, ds: float, dtheta: float, small_angle_rad: float = 0.0
) -> tuple[float, float]:
    """Position after moving ``ds`` along the heading half-way through the step.

    Args:
        x: Start x [m].
        y: Start y [m].
        theta: Start heading [rad].
        ds: Distance travelled [m].
        dtheta: Heading change over the step [rad].
        small_angle_rad: Unused.

    Returns:
        ``(x, y)`` at the end of the step [m].
    """
    mid = theta + dtheta / 2.0
    return x + ds * math.cos(mid), y + ds * math.sin(mid)


def exact_arc_step(
    x: float,
    y: float,
    theta: float,
    ds: float,
    dtheta: float,
    small_angle_rad: float = SMALL_ANGLE_RAD,
) -> tuple[float, float]:
    """Position after driving the circular arc of length ``ds`` turning by ``dtheta``.

    Args:
        x: Start x [m].
        y: Start y [m].
        theta: Start heading [rad].
        ds: Arc length [m].
        dtheta: Heading change over the arc [rad].
        small_angle_rad: Below this ``|dtheta|`` [rad] the midpoint step is used instead.

    Returns:
        ``(x, y)`` at the end of the arc [m].
    """
    if abs(dtheta) < small_angle_rad:
        mid = theta + dtheta / 2.0
        return x + ds * math.cos(mid), y + ds * math.sin(mid)
    theta1 = theta + dtheta
    radius = ds / dtheta
    return (
        x + radius * (math.sin(theta1) - math.sin(theta)),
        y - radius * (math.cos(theta1) - math.cos(theta)),
    )


_STEPS: dict[str, StepFn] = {
    "euler": euler_step,
    "midpoint": midpoint_step,
    "exact_arc": exact_arc_step,
}


def integrate(
    method: str,
    x0: float,
    y0: float,
    theta0: float,
    ds: np.ndarray,
    dtheta: np.ndarray,
    small_angle_rad: float = SMALL_ANGLE_RAD,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Integrate a whole sequence of steps at once.

    Args:
        method: ``"euler"``, ``"midpoint"`` or ``"exact_arc"``.
        x0: Start x [m].
        y0: Start y [m].
        theta0: Start heading [rad] (unwrapped).
        ds: Distance of each step [m], shape (N,).
        dtheta: Heading change of each step [rad], shape (N,).
        small_angle_rad: Exact-arc fallback threshold [rad].

    Returns:
        ``(x, y, theta)`` after each step, each of shape (N,) [m, m, rad unwrapped].
    """
    ds = np.asarray(ds, dtype=np.float64)
    dtheta = np.asarray(dtheta, dtype=np.float64)
    # Sequential cumulative sums (np.cumsum is not pairwise) reproduce the streaming
    # estimator's `theta += dtheta` bit for bit.
    theta = np.cumsum(np.concatenate(([theta0], dtheta)))
    th0 = theta[:-1]
    if method == "euler":
        dx, dy = ds * np.cos(th0), ds * np.sin(th0)
    elif method == "midpoint":
        mid = th0 + dtheta / 2.0
        dx, dy = ds * np.cos(mid), ds * np.sin(mid)
    elif method == "exact_arc":
        # One sine and cosine per pose instead of two per step; the few small-angle steps are
        # then redone as midpoint steps.
        sin_th, cos_th = np.sin(theta), np.cos(theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            radius = ds / dtheta
            dx = radius * (sin_th[1:] - sin_th[:-1])
            dy = -(radius * (cos_th[1:] - cos_th[:-1]))
        small = np.flatnonzero(np.abs(dtheta) < small_angle_rad)
        if small.size:
            mid = th0[small] + dtheta[small] / 2.0
            dx[small] = ds[small] * np.cos(mid)
            dy[small] = ds[small] * np.sin(mid)
    else:
        raise ConfigError(f"integrator.method must be one of {METHODS}, got {method!r}")
    x = np.cumsum(np.concatenate(([x0], dx)))[1:]
    y = np.cumsum(np.concatenate(([y0], dy)))[1:]
    return x, y, theta[1:]


@dataclass(frozen=True, slots=True)
class Integrator:
    """The integration stage of a profile.

    Attributes:
        method: ``"euler"`` (paper eq. 5), ``"midpoint"`` or ``"exact_arc"``.
        small_angle_rad: Exact-arc fallback threshold [rad], > 0.
    """

    method: str = "exact_arc"
    small_angle_rad: float = SMALL_ANGLE_RAD

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ConfigError(f"integrator.method must be one of {METHODS}, got {self.method!r}")
        value = self.small_angle_rad
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise ConfigError(f"integrator.small_angle_rad must be a number, got {value!r}")
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"integrator.small_angle_rad must be > 0 and finite, got {value!r}")

    @property
    def step(self) -> StepFn:
        """The scalar step function ``f(x, y, theta, ds, dtheta, small_angle_rad) -> (x, y)``."""
        return _STEPS[self.method]
