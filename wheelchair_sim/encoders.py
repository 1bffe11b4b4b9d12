"""Simulated wheel encoders: true wheel angles in, cumulative quadrature counts out.

The chain per wheel, evaluated at each latch instant of the device: belt backlash (a dead band
between wheel and encoder shaft), tyre compression (counts scaled by nominal / loaded radius,
because the rigid simulated tyre cannot deflect), a speed-dependent reading error (extra counts
above some speed, the kind Table I shows), quantisation to counts (belt ratio x PPR x decoding
from :class:`~odometry.geometry.ChairGeometry`), then missed and spurious counts. The device
latches every ``sample_period_s`` with jitter, stamps its own (drifting) clock and may drop
frames; counts are cumulative, so a dropped frame loses no distance. Every source is off by
default and has its own parameter; the random ones draw from one seeded numpy Generator.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from odometry.geometry import ChairGeometry
from odometry.samples import EncoderSample
from wheelchair_sim.twin_errors import ENCODER_PRESETS, EncoderErrors

__all__ = ["ENCODER_PRESETS", "EncoderErrors", "SimulatedEncoders", "window_speeds"]


def _interp(knots: tuple[float, ...], values: tuple[float, ...], x: float) -> float:
    """np.interp for one float, without numpy's per-call overhead."""
    i = bisect.bisect_right(knots, x)
    if i == 0:
        return values[0]
    if i == len(knots):
        return values[-1]
    x0, x1 = knots[i - 1], knots[i]
    return values[i - 1] + (values[i] - values[i - 1]) * (x - x0) / (x1 - x0)


class _Wheel:
    """One wheel's encoder state: dead band, read angle, integer count offset."""

    __slots__ = ("offset", "radius", "read", "shaft", "speed_error", "wheel")

    def __init__(self, angle: float, speed_error: tuple[float, ...], radius: float) -> None:
        self.wheel = angle  # true wheel angle at the last latch [rad]
        self.shaft = angle  # encoder shaft angle, in wheel angle [rad]
        self.read = 0.0  # angle the counts represent, from reset [rad]
        self.offset = 0  # missed and spurious counts [counts]
        self.speed_error = speed_error
        self.radius = radius  # nominal wheel radius [m]


class SimulatedEncoders:
    """The two encoders and the device that latches them.

    Args:
        geometry: Counts per revolution (belt ratio, PPR, decoding) and nominal radii.
        errors: Error sources; ``None`` for ideal encoders.
        seed: Seed of the random error sources.
    """

    def __init__(
        self, geometry: ChairGeometry, errors: EncoderErrors | None = None, seed: int = 0
    ) -> None:
        self.geometry = geometry
        self.errors = errors or EncoderErrors()
        self._seed = seed
        self._counts_per_rad = geometry.counts_per_rev / (2.0 * math.pi)
        self.reset(0.0, 0.0)

    def reset(self, left_angle: float, right_angle: float, t: float = 0.0) -> None:
        """Zero the counts at the given wheel angles [rad] and restart the latch clock at t [s]."""
        e = self.errors
        self._rng = np.random.default_rng(self._seed)
        g = self.geometry
        self._left = _Wheel(left_angle, e.left_speed_error, g.left_wheel_radius_m)
        self._right = _Wheel(right_angle, e.right_speed_error, g.right_wheel_radius_m)
        self._last_t = t
        self._index = 0
        self._t0 = t
        self._loads = (0.0, 0.0)
        self._random = e.missed_count_prob > 0 or e.spurious_count_prob > 0
        self.next_time = self._schedule()

    def _schedule(self) -> float:
        self._index += 1
        t = self._t0 + self._index * self.errors.sample_period_s
        if self.errors.sample_jitter_s > 0:
            limit = self.errors.sample_period_s / 4
            t += float(np.clip(self._rng.normal(0.0, self.errors.sample_jitter_s), -limit, limit))
        return t

    def set_loads(self, left_n: float, right_n: float) -> None:
        """Normal loads on the tyres [N], used by tyre compression until the next call."""
        self._loads = (left_n, right_n)

    def latch(self, t: float, left_angle: float, right_angle: float) -> EncoderSample | None:
        """Latch both counters at true time t [s] and true wheel angles [rad].

        Call it at :attr:`next_time`; it schedules the next latch.

        Returns:
            The sample the host receives, or ``None`` if the frame was dropped.
        """
        dt = t - self._last_t
        self._last_t = t
        left = self._count(self._left, left_angle, dt, self._loads[0])
        right = self._count(self._right, right_angle, dt, self._loads[1])
        self.next_time = self._schedule()
        e = self.errors
        if e.dropped_frame_prob > 0 and self._rng.random() < e.dropped_frame_prob:
            return None
        stamp = t * (1.0 + e.clock_drift_ppm * 1e-6) if e.clock_drift_ppm else t
        return EncoderSample(stamp, left, right)

    def _count(self, w: _Wheel, angle: float, dt: float, load: float) -> int:
        e = self.errors
        half = e.backlash_rad / 2.0
        shaft = w.shaft
        if angle - shaft > half:
            shaft = angle - half
        elif shaft - angle > half:
            shaft = angle + half
        step = shaft - w.shaft
        w.shaft = shaft
        w.wheel = angle
        scale = 1.0
        if e.tyre_stiffness_n_per_m > 0 and load > 0:
            scale = w.radius / (w.radius - load / e.tyre_stiffness_n_per_m)
        if w.speed_error and dt > 0:
            scale += _interp(e.speed_error_knots_rad_s, w.speed_error, abs(step) / dt)
        before = math.floor(w.read * self._counts_per_rad)
        w.read += step * scale if scale != 1.0 else step
        counts = math.floor(w.read * self._counts_per_rad)
        if self._random and counts != before:
            w.offset += self._glitches(counts - before)
        return counts + w.offset

    def _glitches(self, delta: int) -> int:
        e, n = self.errors, abs(delta)
        change = 0
        if e.missed_count_prob > 0:
            change -= int(self._rng.binomial(n, e.missed_count_prob)) * (1 if delta > 0 else -1)
        if e.spurious_count_prob > 0:
            k = int(self._rng.binomial(n, e.spurious_count_prob))
            if k:
                change += 2 * int(self._rng.binomial(k, 0.5)) - k
        return change


def window_speeds(
    samples: list[EncoderSample], geometry: ChairGeometry, window_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Wheel speeds as a microcontroller computes them: counts over a window, over its length.

    Args:
        samples: Consecutive samples of one epoch.
        geometry: Supplies the counts per revolution.
        window_s: Window length [s]; each window spans the samples closest to it.

    Returns:
        ``(t, left, right)``: window end times [s] and wheel speeds [rad/s].
    """
    t = np.array([s.t for s in samples])
    left = np.array([s.left_ticks for s in samples], dtype=float)
    right = np.array([s.right_ticks for s in samples], dtype=float)
    ends = np.arange(t[0] + window_s, t[-1] + 1e-12, window_s)
    i1 = np.searchsorted(t, ends - 1e-12)
    i0 = np.searchsorted(t, ends - window_s - 1e-12)
    span = t[i1] - t[i0]
    ok = span > 0
    i0, i1, span = i0[ok], i1[ok], span[ok]
    k = geometry.rad_per_count
    return t[i1], (left[i1] - left[i0]) * k / span, (right[i1] - right[i0]) * k / span
