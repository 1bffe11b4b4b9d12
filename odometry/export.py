"""Trajectory files in the TUM format (read by evo and most SLAM tools).

One pose per line, space separated: ``t x y z qx qy qz qw`` (seconds, metres, a unit quaternion
x y z w). A planar pose has z = 0 and yaw ``th`` gives ``qz = sin(th / 2)``, ``qw = cos(th / 2)``.
Lines starting with ``#`` are comments.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from odometry.errors import ConfigError
from odometry.trajectory import Trajectory

HEADER = "# t x y z qx qy qz qw"


def write_tum(path: str | Path, trajectory: Trajectory) -> None:
    """Write a trajectory as a TUM file (full float precision).

    Args:
        path: Output file; its parent folder must exist.
        trajectory: Poses [s, m, rad]; the unwrapped heading gives the quaternion.

    Raises:
        OSError: The file cannot be written (the caller words it for the user).
    """
    half = trajectory.heading_unwrapped / 2.0
    rows = np.column_stack(
        [
            trajectory.t,
            trajectory.x,
            trajectory.y,
            np.zeros(len(trajectory)),
            np.zeros(len(trajectory)),
            np.zeros(len(trajectory)),
            np.sin(half),
            np.cos(half),
        ]
    )
    lines = [HEADER, *(" ".join(repr(float(v)) for v in row) for row in rows)]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def read_tum(path: str | Path) -> Trajectory:
    """Read a planar TUM file.

    Args:
        path: The file.

    Returns:
        The trajectory; yaw is ``2 * atan2(qz, qw)``, unwrapped along the file.

    Raises:
        ConfigError: Missing file, or a line without 8 numbers (names file and line).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read: {exc}") from None
    rows = []
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        parts = line.split()
        try:
            values = [float(p) for p in parts]
        except ValueError:
            values = []
        if len(values) != 8:
            raise ConfigError(f"{path}:{number}: expected 8 numbers 't x y z qx qy qz qw'")
        rows.append(values)
    data = np.array(rows, dtype=np.float64).reshape(-1, 8)
    yaw = 2.0 * np.arctan2(data[:, 6], data[:, 7])
    return Trajectory.from_unwrapped(data[:, 0], data[:, 1], data[:, 2], np.unwrap(yaw))
