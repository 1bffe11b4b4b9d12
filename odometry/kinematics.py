"""Differential-drive kinematics, paper eq. (2), with per-wheel radii.

Forward: wheel angular speeds to body twist. Inverse: body twist to wheel angular speeds (the
twin's speed controller uses it). Both accept floats or numpy arrays.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np

ArrayOrFloat = TypeVar("ArrayOrFloat", float, np.ndarray)


def forward(
    left_rad_s: ArrayOrFloat,
    right_rad_s: ArrayOrFloat,
    left_radius_m: float,
    right_radius_m: float,
    separation_m: float,
) -> tuple[ArrayOrFloat, ArrayOrFloat]:
    """Body twist from wheel speeds, paper eq. (2).

    Args:
        left_rad_s: Left wheel angular speed [rad/s], forward positive.
        right_rad_s: Right wheel angular speed [rad/s], forward positive.
        left_radius_m: Effective left wheel radius [m].
        right_radius_m: Effective right wheel radius [m].
        separation_m: Effective wheel separation [m].

    Returns:
        ``(v, omega)``: forward speed [m/s] and yaw rate [rad/s], counter-clockwise positive.
    """
    vl = left_rad_s * left_radius_m
    vr = right_rad_s * right_radius_m
    return (vr + vl) / 2.0, (vr - vl) / separation_m


def inverse(
    v_m_s: ArrayOrFloat,
    omega_rad_s: ArrayOrFloat,
    left_radius_m: float,
    right_radius_m: float,
    separation_m: float,
) -> tuple[ArrayOrFloat, ArrayOrFloat]:
    """Wheel speeds that produce a body twist; the inverse of :func:`forward`.

    Args:
        v_m_s: Forward speed [m/s].
        omega_rad_s: Yaw rate [rad/s], counter-clockwise positive.
        left_radius_m: Effective left wheel radius [m].
        right_radius_m: Effective right wheel radius [m].
        separation_m: Effective wheel separation [m].

    Returns:
        ``(left, right)`` wheel angular speeds [rad/s].
    """
    half = omega_rad_s * separation_m / 2.0
    return (v_m_s - half) / left_radius_m, (v_m_s + half) / right_radius_m
