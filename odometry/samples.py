"""The seam between producers of encoder data and the odometry core.

The twin's encoder model, the serial source and the raw-log replayer all yield
:class:`EncoderSample` records; the odometry core consumes nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class EncoderSample:
    """One latched reading of both wheel encoders.

    Attributes:
        t: Device time [s]; strictly increasing within an epoch.
        left_ticks: Cumulative quadrature count of the left wheel [counts], an unbounded int
            (the hardware layer unwraps the device's 32-bit counter; the twin counts directly).
        right_ticks: Cumulative quadrature count of the right wheel [counts].
        epoch: Increments whenever the counts restart (a device reboot). The core never
            differences counts across epochs and never jumps the pose at one.
    """

    t: float
    left_ticks: int
    right_ticks: int
    epoch: int = 0
