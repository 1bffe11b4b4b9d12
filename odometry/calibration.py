"""Fitting calibrations from data: the paper's two, and the chair geometry beside them.

The paper's fits are the per-wheel rpm map and the heading gain; :func:`fit_rpm_map` also
reports what the paper did not, the residual of every row, so a poor fit is visible.

The geometry fits find the multipliers of :class:`odometry.geometry.ChairGeometry` from runs
on the floor whose true distance and heading change are known: each run is given by its total
wheel angles (counts x ``rad_per_count``) [rad]. The odometry's distance and heading change are
linear in those angles, ``d = (rl phi_l + rr phi_r) / 2`` and ``dtheta = (rr phi_r - rl phi_l) /
b``, whatever the integrator, so each fit is a closed-form least squares:

1. :func:`fit_radius_ratio`: right over left radius, from the curvature of straight runs;
2. :func:`fit_radius_scale`: both radii, from the distance of the same runs;
3. :func:`fit_separation_multiplier`: the separation, from in-place turns, with the radii of
   steps 1-2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from odometry.errors import ConfigError, require_number
from odometry.stages import RpmMap


@dataclass(frozen=True)
class RpmFit:
    """A least-squares line ``true_rpm = gain * encoder_rpm + offset_rpm`` for one wheel.

    Attributes:
        gain: Slope [-].
        offset_rpm: Intercept [rpm].
        residuals_rpm: ``true - (gain * encoder + offset)`` for every row [rpm].
        rms_rpm: Root mean square of the residuals [rpm].
    """

    gain: float
    offset_rpm: float
    residuals_rpm: tuple[float, ...]
    rms_rpm: float


@dataclass(frozen=True)
class HeadingGainFit:
    """The paper's heading gain: mean actual turn over mean estimated turn.

    Attributes:
        gain: ``mean(actual) / mean(estimated)`` [-] (paper: 90 / 28 = 3.214, reported as 3.2).
        mean_actual_deg: Mean true heading change [deg].
        mean_estimated_deg: Mean estimated heading change before the gain [deg].
        residuals_deg: ``actual - gain * estimated`` for every trial [deg].
    """

    gain: float
    mean_actual_deg: float
    mean_estimated_deg: float
    residuals_deg: tuple[float, ...]


def _as_floats(name: str, values: Sequence[float] | np.ndarray) -> list[float]:
    out = [float(v) for v in np.asarray(values, dtype=np.float64).ravel()]
    if not all(math.isfinite(v) for v in out):
        raise ConfigError(f"{name} must contain finite numbers only, got {out}")
    return out


def fit_rpm_map(
    tach_rpm: Sequence[float] | np.ndarray, encoder_rpm: Sequence[float] | np.ndarray
) -> RpmFit:
    """Fit one wheel's rpm calibration by ordinary least squares.

    Args:
        tach_rpm: Reference (laser tachometer) speeds [rpm], one per row.
        encoder_rpm: The same wheel's encoder-derived speeds [rpm], same length.

    Returns:
        The fitted line and its per-row residuals.

    Raises:
        ConfigError: Lengths differ, fewer than two rows, a non-finite value, or all encoder
            speeds equal (no slope can be fitted).
    """
    y = _as_floats("tach_rpm", tach_rpm)
    x = _as_floats("encoder_rpm", encoder_rpm)
    if len(x) != len(y):
        raise ConfigError(f"tach_rpm has {len(y)} rows but encoder_rpm has {len(x)}")
    if len(x) < 2:
        raise ConfigError(f"fit_rpm_map needs at least 2 rows, got {len(x)}")
    # Closed-form simple regression in plain floats: deterministic on every machine, so the
    # coefficients written into paper.toml can be compared exactly.
    n = len(x)
    mx, my = math.fsum(x) / n, math.fsum(y) / n
    sxx = math.fsum((xi - mx) ** 2 for xi in x)
    if sxx == 0.0:
        raise ConfigError("encoder_rpm values are all equal: no slope can be fitted")
    sxy = math.fsum((xi - mx) * (yi - my) for xi, yi in zip(x, y, strict=True))
    gain = sxy / sxx
    offset = my - gain * mx
    residuals = tuple(yi - (gain * xi + offset) for xi, yi in zip(x, y, strict=True))
    rms = math.sqrt(math.fsum(r * r for r in residuals) / n)
    return RpmFit(gain=gain, offset_rpm=offset, residuals_rpm=residuals, rms_rpm=rms)


def rpm_map_from_fits(left: RpmFit, right: RpmFit) -> RpmMap:
    """The rpm-map stage from the two wheels' fits.

    Args:
        left: The left wheel's fit [-, rpm].
        right: The right wheel's fit [-, rpm].

    Returns:
        The stage, applying each wheel's gain and offset.
    """
    return RpmMap(
        left_gain=left.gain,
        left_offset_rpm=left.offset_rpm,
        right_gain=right.gain,
        right_offset_rpm=right.offset_rpm,
    )


def fit_heading_gain(
    actual_deg: Sequence[float] | np.ndarray, estimated_deg: Sequence[float] | np.ndarray
) -> HeadingGainFit:
    """Fit the heading gain the way the paper did: the ratio of the mean turns.

    Args:
        actual_deg: True heading change of each trial [deg].
        estimated_deg: Odometry heading change of each trial before the gain [deg].

    Returns:
        The gain and the per-trial residuals after applying it.

    Raises:
        ConfigError: Lengths differ, no trials, a non-finite value, or a zero mean estimate.
    """
    actual = _as_floats("actual_deg", actual_deg)
    estimated = _as_floats("estimated_deg", estimated_deg)
    if len(actual) != len(estimated):
        raise ConfigError(
            f"actual_deg has {len(actual)} trials but estimated_deg has {len(estimated)}"
        )
    if not actual:
        raise ConfigError("fit_heading_gain needs at least one trial")
    mean_actual = math.fsum(actual) / len(actual)
    mean_estimated = math.fsum(estimated) / len(estimated)
    if mean_estimated == 0.0:
        raise ConfigError("estimated_deg has a zero mean: no gain can be fitted")
    gain = mean_actual / mean_estimated
    residuals = tuple(a - gain * e for a, e in zip(actual, estimated, strict=True))
    return HeadingGainFit(
        gain=gain,
        mean_actual_deg=mean_actual,
        mean_estimated_deg=mean_estimated,
        residuals_deg=residuals,
    )


@dataclass(frozen=True)
class MultiplierFit:
    """One fitted geometry factor and what it leaves unexplained.

    Attributes:
        value: The factor [-].
        residuals: ``true - odometry`` after the factor, one per run, in the fitted quantity's
            unit ([m] for a distance, [rad] for a heading change).
        rms: Root mean square of the residuals [m or rad].
    """

    value: float
    residuals: tuple[float, ...]
    rms: float


def _runs(**named: Sequence[float] | np.ndarray) -> list[np.ndarray]:
    """Per-run arrays, checked: 1-D, finite, all the same non-zero length."""
    out = [np.asarray(_as_floats(name, v), dtype=np.float64) for name, v in named.items()]
    names = list(named)
    if len(out[0]) == 0:
        raise ConfigError(f"{names[0]} has no runs: at least one is needed")
    for name, arr in zip(names[1:], out[1:], strict=True):
        if len(arr) != len(out[0]):
            raise ConfigError(f"{names[0]} has {len(out[0])} runs but {name} has {len(arr)}")
    return out


def _lengths(**named: float) -> list[float]:
    """Radii and separations, checked positive and finite [m]."""
    for name, value in named.items():
        require_number("calibration", name, value, 0.0, strict=True)
    return [float(v) for v in named.values()]


def _fit(value: float, residuals: np.ndarray) -> MultiplierFit:
    res = tuple(float(r) for r in residuals)
    return MultiplierFit(value, res, math.sqrt(math.fsum(r * r for r in res) / len(res)))


def fit_radius_scale(
    true_distance_m: Sequence[float] | np.ndarray,
    left_angle_rad: Sequence[float] | np.ndarray,
    right_angle_rad: Sequence[float] | np.ndarray,
    left_radius_m: float,
    right_radius_m: float,
) -> MultiplierFit:
    """The factor on both radii that makes the odometry distance of forward runs the true one.

    Minimises ``sum (D - s d)^2`` with ``d = (rl phi_l + rr phi_r) / 2``: ``s = sum D d / sum
    d^2``. A tyre compressed under load, or encoders reading fast, make ``s < 1``.

    Args:
        true_distance_m: True distance of each run, measured on the floor [m].
        left_angle_rad: Left wheel angle over each run, from the counts [rad].
        right_angle_rad: Right wheel angle over each run [rad].
        left_radius_m: Left radius the angles are read with [m] (effective, ratio applied).
        right_radius_m: Right radius [m].

    Returns:
        ``value`` multiplies both radii [-]; residuals [m].

    Raises:
        ConfigError: Bad lengths or values, no motion, or a scale that is not positive.
    """
    dist, phl, phr = _runs(
        true_distance_m=true_distance_m,
        left_angle_rad=left_angle_rad,
        right_angle_rad=right_angle_rad,
    )
    rl, rr = _lengths(left_radius_m=left_radius_m, right_radius_m=right_radius_m)
    d = (rl * phl + rr * phr) / 2.0
    if not np.any(d):
        raise ConfigError("the wheel angles show no distance: no radius scale can be fitted")
    scale = float(np.dot(dist, d) / np.dot(d, d))
    if scale <= 0:
        raise ConfigError(f"the runs give a radius scale of {scale:g}: wheels driven backwards?")
    return _fit(scale, dist - scale * d)


def fit_radius_ratio(
    true_heading_change_rad: Sequence[float] | np.ndarray,
    true_distance_m: Sequence[float] | np.ndarray,
    left_angle_rad: Sequence[float] | np.ndarray,
    right_angle_rad: Sequence[float] | np.ndarray,
    left_radius_m: float,
    right_radius_m: float,
    separation_m: float,
) -> MultiplierFit:
    """The right-over-left radius factor that gives forward runs their true curvature.

    A left/right radius mismatch curves the odometry path of a straight run. The curvature
    ``dtheta / d`` does not depend on the overall radius scale, so this fit comes first: with
    ``a = rr phi_r``, ``c = rl phi_l`` and ``k = b Theta / (2 D)``, a factor ``q`` on the right
    radius matches the run's curvature when ``q a (1 - k) = c (1 + k)``; least squares over the
    runs gives ``q``. For a straight run (``Theta = 0``) it is ``c / a``, whatever ``b`` is.

    Args:
        true_heading_change_rad: True heading change of each run [rad] (0 for straight).
        true_distance_m: True distance of each run [m].
        left_angle_rad: Left wheel angle over each run [rad].
        right_angle_rad: Right wheel angle over each run [rad].
        left_radius_m: Left radius the angles are read with [m].
        right_radius_m: Right radius [m].
        separation_m: Wheel separation [m].

    Returns:
        ``value`` multiplies the right radius relative to the left [-]; residuals are the true
        heading change minus the odometry's, rescaled to the true distance [rad].

    Raises:
        ConfigError: Bad lengths or values, a run with no distance, a run curved so tightly
            that a wheel stops or reverses (``|k| >= 1``), or a ratio that is not positive.
    """
    theta, dist, phl, phr = _runs(
        true_heading_change_rad=true_heading_change_rad,
        true_distance_m=true_distance_m,
        left_angle_rad=left_angle_rad,
        right_angle_rad=right_angle_rad,
    )
    rl, rr, b = _lengths(
        left_radius_m=left_radius_m, right_radius_m=right_radius_m, separation_m=separation_m
    )
    if np.any(dist <= 0):
        raise ConfigError(f"true_distance_m must be positive for every run, got {dist.tolist()}")
    k = b * theta / (2.0 * dist)
    if np.any(np.abs(k) >= 1):
        raise ConfigError("a run turns so tightly that one wheel stops or reverses: not a drive")
    a, c = rr * phr * (1 - k), rl * phl * (1 + k)
    if not np.any(a):
        raise ConfigError("the right wheel angles are all zero: no radius ratio can be fitted")
    ratio = float(np.dot(a, c) / np.dot(a, a))
    if ratio <= 0:
        raise ConfigError(f"the runs give a radius ratio of {ratio:g}: a wheel driven backwards?")
    arc_r, arc_l = ratio * rr * phr, rl * phl
    predicted = 2.0 * dist * (arc_r - arc_l) / (b * (arc_r + arc_l))
    return _fit(ratio, theta - predicted)


def fit_separation_multiplier(
    true_yaw_rad: Sequence[float] | np.ndarray,
    left_angle_rad: Sequence[float] | np.ndarray,
    right_angle_rad: Sequence[float] | np.ndarray,
    left_radius_m: float,
    right_radius_m: float,
    separation_m: float,
) -> MultiplierFit:
    """The factor on the separation that makes the odometry yaw of turns the true yaw.

    Odometry yaw with factor ``m`` is ``y / m``, ``y = (rr phi_r - rl phi_l) / b``; least
    squares in ``g = 1 / m`` (linear) gives ``g = sum Theta y / sum y^2``. Tyre scrub in
    in-place turns makes the chair turn less than its wheels say, so ``m > 1``.

    Args:
        true_yaw_rad: True heading change of each turn [rad], counter-clockwise positive.
        left_angle_rad: Left wheel angle over each turn [rad].
        right_angle_rad: Right wheel angle over each turn [rad].
        left_radius_m: Effective left radius (after the radius fits) [m].
        right_radius_m: Effective right radius [m].
        separation_m: Nominal separation [m].

    Returns:
        ``value`` multiplies the separation [-]; residuals [rad].

    Raises:
        ConfigError: Bad lengths or values, no turning, or odometry turning against the truth.
    """
    theta, phl, phr = _runs(
        true_yaw_rad=true_yaw_rad, left_angle_rad=left_angle_rad, right_angle_rad=right_angle_rad
    )
    rl, rr, b = _lengths(
        left_radius_m=left_radius_m, right_radius_m=right_radius_m, separation_m=separation_m
    )
    y = (rr * phr - rl * phl) / b
    gain = float(np.dot(theta, y) / np.dot(y, y)) if np.any(y) else 0.0
    if gain <= 0:
        raise ConfigError("the wheels show no turn the way the chair turned: no separation fit")
    return _fit(1.0 / gain, theta - gain * y)
