"""Chair geometry (validation, counts) and paper eq. (2) kinematics."""

import math

import numpy as np
import pytest

from odometry import ChairGeometry, ConfigError, forward, inverse
from odometry.geometry import WHEEL_RADIUS_M, WHEEL_SEPARATION_M

FLOAT_FIELDS = (
    "left_wheel_radius_m",
    "right_wheel_radius_m",
    "wheel_separation_m",
    "belt_ratio",
    "left_radius_multiplier",
    "right_radius_multiplier",
    "separation_multiplier",
)


def test_default_counts_per_revolution_is_12000():
    # 600 pulses/rev x 4 (quadrature, both edges of both phases) x 5 (100:20 belt) = 12,000.
    g = ChairGeometry()
    assert g.counts_per_rev == 12_000
    assert g.rad_per_count == pytest.approx(2 * math.pi / 12_000)
    # One count on a 0.30 m wheel: pi * 0.30 m / 12,000 = 0.0785 mm (DESIGN.md).
    assert g.rad_per_count * WHEEL_RADIUS_M == pytest.approx(0.0785e-3, rel=1e-3)


def test_decoding_and_belt_are_parameters():
    # x1 decoding, no belt: 600 counts per wheel revolution.
    assert ChairGeometry(decoding=1, belt_ratio=1.0).counts_per_rev == 600
    assert ChairGeometry(decoding=2).counts_per_rev == 6_000


def test_multipliers_give_effective_dimensions():
    g = ChairGeometry(
        left_radius_multiplier=1.02, right_radius_multiplier=0.98, separation_multiplier=1.1
    )
    assert g.left_radius_m == pytest.approx(WHEEL_RADIUS_M * 1.02)
    assert g.right_radius_m == pytest.approx(WHEEL_RADIUS_M * 0.98)
    assert g.separation_m == pytest.approx(WHEEL_SEPARATION_M * 1.1)


@pytest.mark.parametrize("field", [*FLOAT_FIELDS, "pulses_per_rev"])
@pytest.mark.parametrize("bad", [0, -1.0, math.nan, math.inf, -math.inf])
def test_zero_negative_nan_inf_raise_naming_the_field(field, bad):
    with pytest.raises(ConfigError, match=rf"geometry\.{field} must be positive and finite"):
        ChairGeometry(**{field: bad})


@pytest.mark.parametrize("bad", ["0.15", None, True])
def test_non_numbers_raise_naming_the_field(bad):
    with pytest.raises(ConfigError, match=r"geometry\.wheel_separation_m must be a number"):
        ChairGeometry(wheel_separation_m=bad)


@pytest.mark.parametrize("bad", [3, 4.0, 8])
def test_decoding_must_be_1_2_or_4(bad):
    with pytest.raises(ConfigError, match=r"geometry\.decoding must be 1, 2 or 4"):
        ChairGeometry(decoding=bad)


def test_pulses_per_rev_must_be_whole():
    with pytest.raises(ConfigError, match=r"geometry\.pulses_per_rev must be a whole number"):
        ChairGeometry(pulses_per_rev=600.5)


# Kinematics with radius 1 m and separation 1 m, so wheel speeds [rad/s] are rim speeds [m/s].


def test_equal_wheel_speeds_drive_straight():
    # v = (1 * 2 + 1 * 2) / 2 = 2 m/s, omega = (2 - 2) / 1 = 0.
    assert forward(2.0, 2.0, 1.0, 1.0, 1.0) == (2.0, 0.0)


def test_opposite_wheel_speeds_turn_in_place():
    # v = (-1 + 1) / 2 = 0, omega = (1 - (-1)) / 1 = 2 rad/s, counter-clockwise.
    assert forward(-1.0, 1.0, 1.0, 1.0, 1.0) == (0.0, 2.0)


def test_right_wheel_faster_turns_left():
    # REP-103: yaw is counter-clockwise positive, so a faster right wheel gives omega > 0.
    v, omega = forward(1.0, 1.5, WHEEL_RADIUS_M, WHEEL_RADIUS_M, WHEEL_SEPARATION_M)
    assert omega > 0 and v > 0
    # omega = r (wr - wl) / b = 0.15 * 0.5 / 0.55 = 0.13636 rad/s.
    assert omega == pytest.approx(0.15 * 0.5 / 0.55)


def test_per_wheel_radii():
    # Left rim 2 rad/s x 0.5 m = 1 m/s, right rim 2 rad/s x 1.5 m = 3 m/s, separation 2 m:
    # v = (1 + 3) / 2 = 2 m/s, omega = (3 - 1) / 2 = 1 rad/s.
    assert forward(2.0, 2.0, 0.5, 1.5, 2.0) == (2.0, 1.0)


def test_inverse_undoes_forward_on_arrays():
    rng = np.random.default_rng(0)
    wl, wr = rng.normal(size=100), rng.normal(size=100)
    v, omega = forward(wl, wr, 0.14, 0.16, 0.55)
    wl2, wr2 = inverse(v, omega, 0.14, 0.16, 0.55)
    np.testing.assert_allclose(wl2, wl, atol=1e-12)
    np.testing.assert_allclose(wr2, wr, atol=1e-12)


def test_inverse_of_a_turn():
    # v = 1 m/s, omega = 1 rad/s, b = 1 m: rims at 1 -/+ 0.5 m/s; radius 1 m gives rad/s.
    assert inverse(1.0, 1.0, 1.0, 1.0, 1.0) == (0.5, 1.5)
