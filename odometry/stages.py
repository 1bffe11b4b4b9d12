"""The paper's filters and calibrations as named, separately testable stages.

Order in the pipeline (DESIGN.md, "The paper's pipeline as named stages"):

1. :class:`UpdateInterval`: which samples are update ticks (paper: every 1.0 s).
2. :class:`SpeedSource`: wheel speeds at a tick, from counts over the whole interval or from a
   short window before the tick held for the interval (a microcontroller reporting rpm).
   These two live in :mod:`odometry.sampling` and are re-exported here.
3. :class:`RpmMap`: per-wheel linear tachometer calibration, ``true = gain * measured + offset``.
4. :class:`Equaliser`: the paper's straight-line filter, both wheels set to their mean when they
   differ by less than a threshold.
5. kinematics (paper eq. 2, :mod:`odometry.kinematics`), then :class:`HeadingGain` on the
   heading increment, then the integrator (:mod:`odometry.integrators`).
6. :func:`wrap_heading`: the reported heading in (-pi, pi]; the unwrapped heading is kept.

Every stage that works per tick has a scalar form (streaming) and an array form (batch) with the
same floating-point operations, so the two estimators agree to rounding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from odometry.errors import ConfigError, require_number
from odometry.sampling import SPEED_SOURCES, TICK_TOLERANCE, SpeedSource, UpdateInterval

__all__ = [
    "RPM_TO_RAD_S",
    "SPEED_SOURCES",
    "TICK_TOLERANCE",
    "Equaliser",
    "HeadingGain",
    "RpmMap",
    "SpeedSource",
    "UpdateInterval",
    "wrap_heading",
    "wrap_heading_array",
]

#: rpm to rad/s [rad/s per rpm].
RPM_TO_RAD_S = 2.0 * math.pi / 60.0

_TWO_PI = 2.0 * math.pi


def _map_scalar(w: float, gain: float, offset_rad_s: float) -> float:
    if w == 0.0:
        return 0.0
    return math.copysign(max(gain * abs(w) + offset_rad_s, 0.0), w)


def _map_array(w: np.ndarray, gain: float, offset_rad_s: float) -> np.ndarray:
    mapped = np.copysign(np.maximum(gain * np.abs(w) + offset_rad_s, 0.0), w)
    return np.where(w == 0.0, 0.0, mapped)


@dataclass(frozen=True, slots=True)
class RpmMap:
    """Per-wheel tachometer calibration: ``true_rpm = gain * measured_rpm + offset_rpm``.

    The fit (Table I) is made on forward speeds; the map is applied to the speed magnitude and
    keeps its sign, so reversing mirrors forward driving and a wheel at rest stays at rest. An
    offset that would reverse a slow wheel gives 0 instead.

    Attributes:
        left_gain: Left wheel slope [-], > 0.
        left_offset_rpm: Left wheel intercept [rpm].
        right_gain: Right wheel slope [-], > 0.
        right_offset_rpm: Right wheel intercept [rpm].
    """

    left_gain: float = 1.0
    left_offset_rpm: float = 0.0
    right_gain: float = 1.0
    right_offset_rpm: float = 0.0

    def __post_init__(self) -> None:
        for side in ("left", "right"):
            require_number(
                "rpm_map", f"{side}_gain", getattr(self, f"{side}_gain"), 0.0, strict=True
            )
            offset = getattr(self, f"{side}_offset_rpm")
            if isinstance(offset, bool) or not isinstance(offset, int | float):
                raise ConfigError(f"rpm_map.{side}_offset_rpm must be a number, got {offset!r}")
            if not math.isfinite(offset):
                raise ConfigError(f"rpm_map.{side}_offset_rpm must be finite, got {offset!r}")

    @property
    def is_identity(self) -> bool:
        """True when the map changes nothing."""
        return (self.left_gain, self.left_offset_rpm, self.right_gain, self.right_offset_rpm) == (
            1.0,
            0.0,
            1.0,
            0.0,
        )

    def apply(self, left_rad_s: float, right_rad_s: float) -> tuple[float, float]:
        """Calibrate measured wheel speeds.

        Args:
            left_rad_s: Measured left wheel speed [rad/s].
            right_rad_s: Measured right wheel speed [rad/s].

        Returns:
            Calibrated ``(left, right)`` wheel speeds [rad/s].
        """
        return (
            _map_scalar(left_rad_s, self.left_gain, self.left_offset_rpm * RPM_TO_RAD_S),
            _map_scalar(right_rad_s, self.right_gain, self.right_offset_rpm * RPM_TO_RAD_S),
        )

    def apply_array(
        self, left_rad_s: np.ndarray, right_rad_s: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Array form of :meth:`apply`.

        Args:
            left_rad_s: Measured left wheel speeds [rad/s].
            right_rad_s: Measured right wheel speeds [rad/s].

        Returns:
            Calibrated ``(left, right)`` wheel speeds [rad/s].
        """
        return (
            _map_array(left_rad_s, self.left_gain, self.left_offset_rpm * RPM_TO_RAD_S),
            _map_array(right_rad_s, self.right_gain, self.right_offset_rpm * RPM_TO_RAD_S),
        )


@dataclass(frozen=True, slots=True)
class Equaliser:
    """The paper's straight-line filter: near-equal wheel speeds are set to their mean.

    Attributes:
        enabled: Whether the filter runs.
        threshold_rad_s: When ``|right - left| < threshold_rad_s`` [rad/s] both wheels get the
            mean speed (paper: 0.1 rad/s, the largest discrepancy in Table II), >= 0.
    """

    enabled: bool = False
    threshold_rad_s: float = 0.1

    def __post_init__(self) -> None:
        if not isinstance(self.enabled, bool):
            raise ConfigError(f"equaliser.enabled must be true or false, got {self.enabled!r}")
        require_number("equaliser", "threshold_rad_s", self.threshold_rad_s, 0.0, strict=False)

    def apply(self, left_rad_s: float, right_rad_s: float) -> tuple[float, float]:
        """Equalise near-equal wheel speeds.

        Args:
            left_rad_s: Left wheel speed [rad/s].
            right_rad_s: Right wheel speed [rad/s].

        Returns:
            Filtered ``(left, right)`` wheel speeds [rad/s].
        """
        if self.enabled and abs(right_rad_s - left_rad_s) < self.threshold_rad_s:
            mean = (left_rad_s + right_rad_s) / 2.0
            return mean, mean
        return left_rad_s, right_rad_s

    def apply_array(
        self, left_rad_s: np.ndarray, right_rad_s: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Array form of :meth:`apply`.

        Args:
            left_rad_s: Left wheel speeds [rad/s].
            right_rad_s: Right wheel speeds [rad/s].

        Returns:
            Filtered ``(left, right)`` wheel speeds [rad/s].
        """
        if not self.enabled:
            return left_rad_s, right_rad_s
        near = np.abs(right_rad_s - left_rad_s) < self.threshold_rad_s
        mean = (left_rad_s + right_rad_s) / 2.0
        return np.where(near, mean, left_rad_s), np.where(near, mean, right_rad_s)


@dataclass(frozen=True, slots=True)
class HeadingGain:
    """A proportional gain on every heading increment (paper: 3.2 from five 90-degree turns).

    Attributes:
        gain: Multiplier on the heading increment [-], > 0; 1.0 changes nothing.
    """

    gain: float = 1.0

    def __post_init__(self) -> None:
        require_number("heading", "gain", self.gain, 0.0, strict=True)

    def apply(self, dtheta_rad: float | np.ndarray) -> float | np.ndarray:
        """Scale a heading increment.

        Args:
            dtheta_rad: Heading increment from the kinematics [rad], scalar or array.

        Returns:
            The corrected increment [rad].
        """
        return self.gain * dtheta_rad


def wrap_heading(theta_rad: float) -> float:
    """Wrap a heading to (-pi, pi].

    Args:
        theta_rad: Heading [rad], any value.

    Returns:
        The same direction in (-pi, pi] [rad].
    """
    # Subtract the whole turns k = ceil((theta - pi) / 2 pi); rounding can leave the result a
    # hair outside (-pi, pi], which the folds put back.
    wrapped = theta_rad - _TWO_PI * math.ceil((theta_rad - math.pi) / _TWO_PI)
    if wrapped <= -math.pi:
        return wrapped + _TWO_PI
    if wrapped > math.pi:
        return wrapped - _TWO_PI
    return wrapped


def wrap_heading_array(theta_rad: np.ndarray) -> np.ndarray:
    """Array form of :func:`wrap_heading` (the same operations, so the same results).

    Args:
        theta_rad: Headings [rad], any shape.

    Returns:
        A new array of headings in (-pi, pi] [rad].
    """
    theta_rad = np.asarray(theta_rad, dtype=np.float64)
    # The operations of wrap_heading, in one buffer (np.remainder and np.where are several
    # times slower; the batch estimator wraps every pose).
    wrapped = np.empty_like(theta_rad)
    np.subtract(theta_rad, np.pi, out=wrapped)
    np.divide(wrapped, _TWO_PI, out=wrapped)
    np.ceil(wrapped, out=wrapped)
    np.multiply(wrapped, _TWO_PI, out=wrapped)
    np.subtract(theta_rad, wrapped, out=wrapped)
    low = wrapped <= -np.pi
    if low.any():
        np.add(wrapped, _TWO_PI, out=wrapped, where=low)
    high = wrapped > np.pi
    if high.any():
        np.subtract(wrapped, _TWO_PI, out=wrapped, where=high)
    return wrapped
