"""The paper's filters as separate stages: interval, speed source, rpm map, equaliser, wrap."""

import math

import numpy as np
import pytest

from odometry import ConfigError
from odometry.stages import (
    Equaliser,
    HeadingGain,
    RpmMap,
    SpeedSource,
    UpdateInterval,
    wrap_heading,
    wrap_heading_array,
)


def test_update_interval_grid():
    stage = UpdateInterval(1.0)
    assert not stage.every_sample
    # Epoch started at t0 = 10 s: t = 10.5 is still in slot 0, 11.0 starts slot 1, 13.2 is 3.
    assert [stage.tick_index(t, 10.0) for t in (10.5, 11.0, 13.2)] == [0, 1, 3]
    # Ten steps of 0.1 s sum to 0.9999999999999999 s, and 0.3 / 0.1 is 2.9999999999999996:
    # a sample latched on the grid still opens its slot (the tolerance).
    t = sum([0.1] * 10)
    assert t < 1.0
    assert stage.tick_index(t, 0.0) == 1
    assert UpdateInterval(0.1).tick_index(0.3, 0.0) == 3
    np.testing.assert_array_equal(stage.tick_indices(np.array([10.5, 11.0, 13.2]), 10.0), [0, 1, 3])


def test_zero_interval_means_every_sample():
    assert UpdateInterval(0.0).every_sample


def test_stage_parameters_are_validated():
    with pytest.raises(ConfigError, match=r"update\.interval_s"):
        UpdateInterval(-0.1)
    with pytest.raises(ConfigError, match=r"speed\.source"):
        SpeedSource("rpm")
    with pytest.raises(ConfigError, match=r"speed\.window_s"):
        SpeedSource("window", 0.0)
    with pytest.raises(ConfigError, match=r"rpm_map\.left_gain"):
        RpmMap(left_gain=0.0)
    with pytest.raises(ConfigError, match=r"rpm_map\.right_offset_rpm"):
        RpmMap(right_offset_rpm=math.nan)
    with pytest.raises(ConfigError, match=r"equaliser\.threshold_rad_s"):
        Equaliser(True, -1.0)
    with pytest.raises(ConfigError, match=r"equaliser\.enabled"):
        Equaliser(1, 0.1)
    with pytest.raises(ConfigError, match=r"heading\.gain"):
        HeadingGain(-3.2)


def test_rpm_map_is_linear_in_rpm():
    # true = 2 * measured + 30 rpm; 30 rpm = pi rad/s. Measured 1 rad/s -> 2 + pi rad/s;
    # the right wheel has the identity map.
    stage = RpmMap(left_gain=2.0, left_offset_rpm=30.0)
    left, right = stage.apply(1.0, 1.0)
    assert left == pytest.approx(2.0 + math.pi)
    assert right == 1.0


def test_rpm_map_mirrors_reverse_and_keeps_rest():
    stage = RpmMap(left_gain=2.0, left_offset_rpm=30.0, right_gain=2.0, right_offset_rpm=30.0)
    # Reverse at 1 rad/s mirrors forward: -(2 * 1 + pi). A wheel at rest stays at rest,
    # although the offset alone would be pi rad/s.
    assert stage.apply(-1.0, 0.0) == pytest.approx((-(2.0 + math.pi), 0.0))


def test_rpm_map_negative_offset_never_reverses_a_wheel():
    # true = measured - 60 rpm = measured - 2 pi rad/s; 1 rad/s would become negative: 0.
    stage = RpmMap(left_offset_rpm=-60.0, right_offset_rpm=-60.0)
    assert stage.apply(1.0, 10.0) == pytest.approx((0.0, 10.0 - 2 * math.pi))


def test_rpm_map_array_equals_scalar():
    stage = RpmMap(0.96, 0.7, 0.961, -1.1)
    wl = np.array([-3.0, -0.05, 0.0, 0.05, 0.1, 5.0])
    wr = wl[::-1].copy()
    al, ar = stage.apply_array(wl, wr)
    for k in range(len(wl)):
        assert (al[k], ar[k]) == stage.apply(wl[k], wr[k])


def test_identity_map():
    assert RpmMap().is_identity
    assert not RpmMap(left_gain=1.01).is_identity
    assert RpmMap().apply(-2.5, 3.25) == (-2.5, 3.25)


def test_equaliser_sets_near_equal_wheels_to_their_mean():
    # Table II's worst straight-line row: 1.52 vs 1.57 rad/s differ by 0.05 < 0.1: both 1.545.
    stage = Equaliser(True, 0.1)
    assert stage.apply(1.57, 1.52) == pytest.approx((1.545, 1.545))
    # A real turn (difference 0.5 rad/s) passes unchanged.
    assert stage.apply(1.0, 1.5) == (1.0, 1.5)


def test_equaliser_threshold_is_strict_and_can_be_off():
    # 0.625 - 0.5 = 0.125 exactly (binary fractions): not below a 0.125 threshold.
    assert Equaliser(True, 0.125).apply(0.5, 0.625) == (0.5, 0.625)
    assert Equaliser(False, 0.125).apply(0.5, 0.5625) == (0.5, 0.5625)
    assert Equaliser(True, 0.125).apply(0.5, 0.5625) == (0.53125, 0.53125)


def test_equaliser_array_equals_scalar():
    stage = Equaliser(True, 0.1)
    wl = np.array([1.0, 1.0, 2.0, -1.0])
    wr = np.array([1.05, 1.2, 1.95, -1.09])
    al, ar = stage.apply_array(wl, wr)
    for k in range(4):
        assert (al[k], ar[k]) == stage.apply(wl[k], wr[k])


def test_heading_gain_scales_the_increment():
    # The paper's gain turns the mean raw 28-degree estimate into 90 degrees.
    assert HeadingGain(90 / 28).apply(math.radians(28)) == pytest.approx(math.radians(90))


@pytest.mark.parametrize(
    ("theta", "wrapped"),
    [
        (0.0, 0.0),
        (math.pi, math.pi),  # the interval is closed at +pi
        (-math.pi, math.pi),  # and open at -pi
        (3 * math.pi / 2, -math.pi / 2),
        (-3 * math.pi / 2, math.pi / 2),
        (2 * math.pi + 0.25, 0.25),
        (-20 * math.pi - 0.25, -0.25),
    ],
)
def test_wrap_heading(theta, wrapped):
    assert wrap_heading(theta) == pytest.approx(wrapped, abs=1e-12)
    assert wrap_heading_array(np.array([theta]))[0] == pytest.approx(wrapped, abs=1e-12)


def test_wrapped_heading_stays_in_range():
    theta = np.linspace(-100.0, 100.0, 100_001)
    wrapped = wrap_heading_array(theta)
    assert np.all(wrapped > -math.pi) and np.all(wrapped <= math.pi)
    # Same angle: the difference is a whole number of turns.
    turns = (theta - wrapped) / (2 * math.pi)
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-9)


def test_update_ticks_are_the_first_samples_of_each_slot():
    # Late, irregular samples; slots of 1 s from t0 = 0: slot indices 0 0 0 1 1 2 2 3, so the
    # ticks are the first sample of slots 1, 2 and 3 (indices 3, 5, 7).
    t = np.array([0.0, 0.3, 0.7, 1.05, 1.6, 2.2, 2.9, 3.0])
    np.testing.assert_array_equal(UpdateInterval(1.0).tick_samples(t), [3, 5, 7])
    # Every sample after the reference is a tick when the interval is 0.
    np.testing.assert_array_equal(UpdateInterval(0.0).tick_samples(t), np.arange(1, 8))


# A wheel accelerating as counts = 16,000 t^2 at quarter seconds (whole counts 1000 k^2): over
# [a, b] its mean speed is 16,000 (b^2 - a^2) / (b - a) = 16,000 (a + b) counts/s.
QUARTERS = np.arange(13) / 4
ACCEL = 1000 * np.arange(13) ** 2
TICKS = np.array([4, 8, 12])  # t = 1, 2, 3 s
PREV = np.array([0, 4, 8])  # t = 0, 1, 2 s


@pytest.mark.parametrize(
    ("source", "starts"),
    [
        # Counts over the whole interval: from the previous tick.
        (SpeedSource("counts"), [0.0, 1.0, 2.0]),
        # A 0.5 s window: from the oldest sample at most 0.5 s before the tick.
        (SpeedSource("window", 0.5), [0.5, 1.5, 2.5]),
        # A window shorter than the sample period holds only the tick: the previous sample.
        (SpeedSource("window", 0.1), [0.75, 1.75, 2.75]),
    ],
)
def test_speed_source_measures_over_its_span(source, starts):
    wl, wr = source.wheel_speeds(QUARTERS, ACCEL, -ACCEL, TICKS, PREV, 1.0)
    expected = 16_000 * (np.array(starts) + QUARTERS[TICKS])
    np.testing.assert_allclose(wl, expected, rtol=1e-15)
    np.testing.assert_allclose(wr, -expected, rtol=1e-15)
