"""The batch estimator: the streaming pipeline vectorised over whole arrays.

It applies the same stages with the same floating-point operations in the same order as
:class:`odometry.estimator.OdometryEstimator`, so the two agree to rounding (a property test
holds them to 1e-9 m). Only the loop over epochs is in Python; there are few of them.
"""

from __future__ import annotations

import itertools

import numpy as np

from odometry.errors import ConfigError
from odometry.estimator import Pose
from odometry.geometry import ChairGeometry
from odometry.integrators import integrate_from_start
from odometry.kinematics import forward
from odometry.profile import Profile
from odometry.trajectory import Trajectory


def _counts(name: str, values: np.ndarray) -> np.ndarray:
    """Counts as int64; float input must hold whole numbers (casting would truncate them)."""
    arr = np.asarray(values)
    if arr.dtype.kind == "f" and not np.all(np.isfinite(arr) & (np.floor(arr) == arr)):
        raise ConfigError(f"{name} must hold whole counts, got non-integer values")
    return arr.astype(np.int64, copy=False)


def _epoch_starts(epoch: np.ndarray) -> np.ndarray:
    """Indices where a new epoch segment begins (any change of the epoch value)."""
    changes = np.flatnonzero(epoch[1:] != epoch[:-1]) + 1
    return np.concatenate(([0], changes, [epoch.shape[0]]))


def _accepted(t: np.ndarray) -> np.ndarray:
    """Mask of samples whose time exceeds every earlier accepted one of the segment."""
    # The last accepted time is the running maximum of all earlier times, since a skipped
    # sample is never above it; fmax ignores NaN like the streaming comparison does. A +inf
    # time is skipped without becoming the last accepted time, so it must not enter the
    # maximum (it would reject the rest of the epoch, which the streaming estimator accepts).
    finite_or_nan = np.where(t == np.inf, -np.inf, t)
    earlier = np.fmax.accumulate(np.concatenate(([-np.inf], finite_or_nan[:-1])))
    return (t > earlier) & (t != np.inf)


def _segment_ticks(
    t: np.ndarray,
    left: np.ndarray,
    right: np.ndarray,
    profile: Profile,
    rpc: float,
    closed: bool,
) -> tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """Ticks of one epoch: (start time, tick times, dt, left and right speeds [rad/s]).

    A ``closed`` epoch (a later one follows) ends with a tick at its last accepted sample, as
    the streaming estimator closes an epoch when the next one starts.
    """
    if t.shape[0] and t[0] > -np.inf and t[-1] < np.inf and np.all(t[1:] > t[:-1]):
        # The usual stream (strictly increasing, finite; NaN fails the comparison): every
        # sample is accepted and the three boolean gathers are not needed.
        ta, la, ra = t, left, right
    else:
        ok = _accepted(t)
        ta, la, ra = t[ok], left[ok], right[ok]
    if ta.shape[0] == 0:
        return None
    if profile.update.every_sample and profile.speed.kind == "counts":
        # Every sample is a tick and the reference is the previous one: slices, no gathers.
        span = ta[1:] - ta[:-1]
        wl = (la[1:] - la[:-1]) * rpc / span
        wr = (ra[1:] - ra[:-1]) * rpc / span
        return ta[0], ta[1:], span, wl, wr
    ticks = profile.update.tick_samples(ta)
    last = ta.shape[0] - 1
    if closed and last > 0 and (ticks.shape[0] == 0 or ticks[-1] != last):
        ticks = np.append(ticks, last)
    prev = np.concatenate(([0], ticks[:-1])).astype(np.intp)
    wl, wr = profile.speed.wheel_speeds(ta, la, ra, ticks, prev, rpc)
    return ta[0], ta[ticks], ta[ticks] - ta[prev], wl, wr


def estimate_batch(
    t: np.ndarray,
    left_ticks: np.ndarray,
    right_ticks: np.ndarray,
    epoch: np.ndarray,
    profile: Profile,
    geometry: ChairGeometry | None = None,
    start: Pose | None = None,
) -> Trajectory:
    """Estimate a whole trajectory from arrays of encoder samples.

    Args:
        t: Device times [s], shape (N,).
        left_ticks: Cumulative left counts [counts], int64, shape (N,).
        right_ticks: Cumulative right counts [counts], int64, shape (N,).
        epoch: Epoch of each sample, shape (N,).
        profile: Odometry profile.
        geometry: Chair geometry; default the profile's, else the nominal one.
        start: Initial pose; default the origin.

    Returns:
        The start pose at the first accepted sample's time, then one row per update tick, with
        ``v`` [m/s] and ``omega`` [rad/s] (0 on the start row).

    Raises:
        ConfigError: The arrays are not 1-D of one length, or counts are not whole numbers.
    """
    t = np.asarray(t, dtype=np.float64)
    left = _counts("left_ticks", left_ticks)
    right = _counts("right_ticks", right_ticks)
    epoch = np.asarray(epoch)
    if t.ndim != 1 or not (t.shape == left.shape == right.shape == epoch.shape):
        raise ConfigError(
            "t, left_ticks, right_ticks and epoch must be 1-D arrays of one length, got shapes "
            f"{t.shape}, {left.shape}, {right.shape}, {epoch.shape}"
        )
    geometry = geometry or profile.geometry or ChairGeometry()
    start = start or Pose()
    rpc = geometry.rad_per_count
    parts = []
    bounds = _epoch_starts(epoch) if t.shape[0] else np.array([0, 0])
    for lo, hi in itertools.pairwise(bounds):
        closed = hi < t.shape[0]
        seg = _segment_ticks(t[lo:hi], left[lo:hi], right[lo:hi], profile, rpc, closed)
        if seg is not None:
            parts.append(seg)
    t0 = parts[0][0] if parts else start.t
    if len(parts) == 1:
        tt, dt, wl, wr = parts[0][1:]
    elif parts:
        tt, dt, wl, wr = (np.concatenate([p[i] for p in parts]) for i in range(1, 5))
    else:
        tt = dt = wl = wr = np.empty(0)
    if not profile.rpm_map.is_identity:
        wl, wr = profile.rpm_map.apply_array(wl, wr)
    wl, wr = profile.equaliser.apply_array(wl, wr)
    g = geometry
    v, omega = forward(wl, wr, g.left_radius_m, g.right_radius_m, g.separation_m)
    dtheta = profile.heading_gain.gain * (omega * dt)
    x, y, th = integrate_from_start(
        profile.integrator.method,
        start.x,
        start.y,
        start.heading_unwrapped,
        v * dt,
        dtheta,
        profile.integrator.small_angle_rad,
    )
    n = tt.shape[0] + 1
    t_out, v_out, omega_out = np.empty(n), np.empty(n), np.empty(n)
    t_out[0], v_out[0], omega_out[0] = t0, 0.0, 0.0
    t_out[1:], v_out[1:] = tt, v
    np.divide(dtheta, dt, out=omega_out[1:])
    return Trajectory.from_unwrapped(t_out, x, y, th, v_out, omega_out)
