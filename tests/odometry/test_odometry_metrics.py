"""Error metrics against ground truth, and TUM trajectory files."""

import math

import numpy as np
import pytest

from odometry import ConfigError, Trajectory
from odometry.export import read_tum, write_tum
from odometry.metrics import (
    align_start,
    ate_rmse,
    distance_travelled,
    drift_percent,
    end_point_error,
    evaluate,
    relative_error_per_metre,
)
from odometry.paper_data import table3_square_path_m


def square_trajectories():
    # Paper Table III: the corners of the 6 x 6 m square, one per second, heading 0 for all.
    sq = table3_square_path_m()
    t = np.arange(5.0)
    zero = np.zeros(5)
    est = Trajectory(t, sq.odometry_xy_m[:, 0], sq.odometry_xy_m[:, 1], zero)
    truth = Trajectory(t, sq.actual_xy_m[:, 0], sq.actual_xy_m[:, 1], zero)
    return est, truth


def test_distance_travelled_round_the_square():
    _, truth = square_trajectories()
    assert distance_travelled(truth) == pytest.approx(24.0)  # 4 sides of 6 m


def test_paper_square_end_point_and_drift():
    est, truth = square_trajectories()
    err = end_point_error(est, truth)
    # The paper: the chair returned to (0, 0) while odometry said (-0.47, 0.38).
    assert (err.dx, err.dy) == pytest.approx((-0.47, 0.38))
    assert err.distance == pytest.approx(math.hypot(0.47, 0.38))  # 0.604 m
    assert err.heading == 0.0
    # Drift: 0.604 m over 24 m travelled = 2.52 %.
    assert drift_percent(est, truth) == pytest.approx(100 * math.hypot(0.47, 0.38) / 24)


def test_paper_square_ate():
    est, truth = square_trajectories()
    # Corner errors (estimate - truth): (0, 0), (-0.45, 0), (-0.45, -0.5), (-0.47, -0.5),
    # (-0.47, 0.38). Squared: 0, 0.2025, 0.4525, 0.4709, 0.3653; mean 0.29824; RMSE 0.54611.
    assert ate_rmse(est, truth) == pytest.approx(math.sqrt(0.29824), rel=1e-9)


def straight_truth(n=101, length=10.0):
    t = np.linspace(0.0, length, n)
    return Trajectory(t, t.copy(), np.zeros(n), np.zeros(n))


def test_start_alignment_removes_a_rigid_offset():
    # The estimate is the true straight line seen from a frame at (5, 5) turned 90 degrees: it
    # runs along +y from (5, 5). Aligned, it matches the truth exactly.
    truth = straight_truth()
    t = truth.t
    est = Trajectory(t, np.full_like(t, 5.0), 5.0 + t, np.full_like(t, math.pi / 2))
    aligned = align_start(est, truth)
    np.testing.assert_allclose(aligned.x, truth.x, atol=1e-12)
    np.testing.assert_allclose(aligned.y, 0.0, atol=1e-12)
    np.testing.assert_allclose(aligned.heading, 0.0, atol=1e-12)
    assert ate_rmse(est, truth) == pytest.approx(0.0, abs=1e-12)
    assert end_point_error(est, truth).distance == pytest.approx(0.0, abs=1e-12)
    # Without alignment the end is off by (5 - 10, 15 - 0).
    raw = end_point_error(est, truth, align=False)
    assert (raw.dx, raw.dy) == pytest.approx((-5.0, 15.0))


def test_start_alignment_of_a_curve_seen_from_another_start_pose():
    # Truth: a left arc of radius 2 m from P0 = (2, -1) at heading 0.7 rad, 0.3 rad/s for 10 s.
    # The estimate is the same motion started from its own pose E0 = (3, 4, -1.0): positions
    # R(phi) (p - P0) + E0 and headings th + phi, phi = -1.0 - 0.7. Aligning start poses
    # undoes exactly this rigid motion, so every metric of position and heading is zero.
    t = np.linspace(0.0, 10.0, 201)
    th = 0.7 + 0.3 * t
    px = 2.0 + 2.0 * (np.sin(th) - math.sin(0.7))
    py = -1.0 - 2.0 * (np.cos(th) - math.cos(0.7))
    truth = Trajectory(t, px, py, th, heading_unwrapped=th)
    phi = -1.0 - 0.7
    c, s = math.cos(phi), math.sin(phi)
    ex = 3.0 + c * (px - 2.0) - s * (py + 1.0)
    ey = 4.0 + s * (px - 2.0) + c * (py + 1.0)
    est = Trajectory(t, ex, ey, th + phi, heading_unwrapped=th + phi)
    aligned = align_start(est, truth)
    np.testing.assert_allclose(aligned.x, px, atol=1e-12)
    np.testing.assert_allclose(aligned.y, py, atol=1e-12)
    np.testing.assert_allclose(aligned.heading_unwrapped, th, atol=1e-12)
    assert ate_rmse(est, truth) == pytest.approx(0.0, abs=1e-12)
    end = end_point_error(est, truth)
    assert (end.distance, end.heading) == pytest.approx((0.0, 0.0), abs=1e-12)
    assert relative_error_per_metre(est, truth) == pytest.approx(0.0, abs=1e-12)


def test_ate_of_a_scale_error_closed_form():
    # Estimate 10% long on a straight line: error 0.1 t at t = 0, 0.1, ..., 10 s. The mean of
    # (0.1 t)^2 is 0.01 * 0.01 * sum(k^2, k = 0..100) / 101 = 1e-4 * 338,350 / 101 = 0.335.
    truth = straight_truth()
    est = Trajectory(truth.t, 1.1 * truth.x, np.zeros(101), np.zeros(101))
    assert ate_rmse(est, truth) == pytest.approx(math.sqrt(0.335), rel=1e-12)


def test_truth_is_interpolated_at_estimate_times():
    # Truth at 100 Hz, estimate at 1 Hz at times between the truth's samples: no error.
    truth = straight_truth(n=1001)
    t = np.arange(10) + 0.0037
    est = Trajectory(t, t.copy(), np.zeros(10), np.zeros(10))
    assert ate_rmse(est, truth) == pytest.approx(0.0, abs=1e-12)


def test_relative_error_of_a_radius_10_percent_too_large():
    # Wheels believed 10% larger: every true metre is estimated as 1.1 m, 0.1 m/m, whatever
    # the start alignment (the estimate also starts rotated by 30 degrees).
    truth = straight_truth()
    t = truth.t
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    est = Trajectory(t, 1.1 * t * c, 1.1 * t * s, np.full_like(t, math.radians(30)))
    assert relative_error_per_metre(est, truth) == pytest.approx(0.1, rel=1e-9)
    # End-point error 1 m over 10 m travelled: 10 % drift.
    assert drift_percent(est, truth) == pytest.approx(10.0)


def test_relative_error_needs_a_segment():
    truth = straight_truth(length=0.5)
    assert math.isnan(relative_error_per_metre(truth, truth))
    with pytest.raises(ConfigError, match="segment_m"):
        relative_error_per_metre(truth, truth, segment_m=0.0)


def test_evaluate_collects_every_metric():
    est, truth = square_trajectories()
    d = evaluate(est, truth).to_dict()
    assert d["end_dx"] == pytest.approx(-0.47) and d["distance_travelled_m"] == pytest.approx(24)
    assert set(d) == {
        "end_dx",
        "end_dy",
        "end_distance",
        "end_heading",
        "ate_rmse_m",
        "relative_error_per_m",
        "drift_percent",
        "distance_travelled_m",
    }


def test_heading_error_is_wrapped():
    # Estimate ends at 179 degrees, truth at -179: the error is -2 degrees, not 358.
    t = np.array([0.0, 1.0])
    est = Trajectory(t, np.zeros(2), np.zeros(2), np.radians([0.0, 179.0]))
    truth = Trajectory(t, np.zeros(2), np.zeros(2), np.radians([0.0, -179.0]))
    assert math.degrees(end_point_error(est, truth).heading) == pytest.approx(-2.0)


def test_trajectory_shapes_are_checked():
    with pytest.raises(ConfigError, match=r"trajectory\.x has 2 rows, expected 3"):
        Trajectory(np.zeros(3), np.zeros(2), np.zeros(3), np.zeros(3))
    with pytest.raises(ConfigError, match="times go back"):
        Trajectory(np.array([0.0, 1.0, 0.5]), np.zeros(3), np.zeros(3), np.zeros(3)).interpolate(
            [0.2]
        )


def test_tum_round_trip_and_quaternion(tmp_path):
    t = np.array([0.0, 0.5, 1.0])
    heading = np.array([0.0, math.pi / 2, 3.0])
    traj = Trajectory(t, np.array([0.0, 1.0, 2.0]), np.array([0.0, -1.0, 0.25]), heading)
    path = tmp_path / "est.tum"
    write_tum(path, traj)
    lines = path.read_text().splitlines()
    assert lines[0].startswith("#")
    # Yaw 90 degrees: qz = sin(45 deg) = qw = cos(45 deg) = 0.7071; z, qx, qy are 0.
    fields = [float(v) for v in lines[2].split()]
    assert fields[:4] == [0.5, 1.0, -1.0, 0.0]
    assert fields[4:] == pytest.approx([0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)])
    # Yaw 3 rad tells qz from qw: qz = sin(1.5) = 0.9975, qw = cos(1.5) = 0.0707, in that order.
    fields = [float(v) for v in lines[3].split()]
    assert fields[4:] == pytest.approx([0.0, 0.0, math.sin(1.5), math.cos(1.5)], abs=1e-15)
    back = read_tum(path)
    np.testing.assert_array_equal(back.t, t)
    np.testing.assert_array_equal(back.x, traj.x)
    np.testing.assert_array_equal(back.y, traj.y)
    np.testing.assert_allclose(back.heading, heading, atol=1e-15)


def test_tum_read_errors_name_file_and_line(tmp_path):
    path = tmp_path / "bad.tum"
    path.write_text("# header\n0 0 0 0 0 0 0 1\n1 2 3\n")
    with pytest.raises(ConfigError, match=r"bad\.tum:3: expected 8 numbers"):
        read_tum(path)
    with pytest.raises(ConfigError, match="cannot read"):
        read_tum(tmp_path / "missing.tum")


def test_tum_keeps_a_heading_beyond_a_turn(tmp_path):
    # Unwrapped yaw 0, 2, 4, 6, 8 rad: the quaternion of 8 rad is that of 8 - 4 pi (q and -q
    # are one rotation), and reading back unwraps along the file to 8 rad again.
    hu = np.array([0.0, 2.0, 4.0, 6.0, 8.0])
    traj = Trajectory.from_unwrapped(np.arange(5.0), np.zeros(5), np.zeros(5), hu)
    path = tmp_path / "spin.tum"
    write_tum(path, traj)
    back = read_tum(path)
    np.testing.assert_allclose(back.heading_unwrapped, hu, atol=1e-12)
    np.testing.assert_allclose(back.heading, traj.heading, atol=1e-12)
