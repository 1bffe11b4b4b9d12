"""The paper-style tables of a run, built from the trials' metrics.

- ``corners``: like Table III, odometry against actual position at each mark (mean over trials);
- ``heading``: like the paper's heading trials, true against estimated turn per trial;
- ``rpm``: like Table I, true ("tachometer") against encoder rpm per stand step;
- ``wheel_speed``: like Table II, right against left encoder speed per straight run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Table:
    """A small table of numbers for reports and ``metrics.json``.

    Attributes:
        title: One line naming the table and its paper counterpart.
        columns: Column headers, with units.
        rows: Rows of numbers (None for a missing value) or strings.
        note: A line printed under the table.
    """

    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple, ...]
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {
            "title": self.title,
            "columns": list(self.columns),
            "rows": [list(r) for r in self.rows],
            "note": self.note,
        }

    def format(self, digits: int = 2) -> str:
        """The table as aligned text."""

        def cell(v: Any) -> str:
            if v is None:
                return "-"
            if isinstance(v, float):
                return f"{v:.{digits}f}"
            return str(v)

        cells = [list(self.columns), *[[cell(v) for v in r] for r in self.rows]]
        widths = [max(len(row[i]) for row in cells) for i in range(len(self.columns))]
        lines = [self.title]
        for k, row in enumerate(cells):
            lines.append("  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)))
            if k == 0:
                lines.append("  ".join("-" * w for w in widths))
        if self.note:
            lines.append(self.note)
        return "\n".join(lines)


def _mean(values: list[float | None]) -> float | None:
    vals = [v for v in values if v is not None and math.isfinite(v)]
    return sum(vals) / len(vals) if vals else None


def corner_table(trials: list[Any]) -> Table | None:
    """Table III: mean odometry and actual position at each mark [m]."""
    per_trial = [t.metrics["corners"] for t in trials]
    if not per_trial or not per_trial[0]:
        return None
    n = min(len(c) for c in per_trial)
    rows = []
    for k in range(n):
        ox = _mean([c[k]["odometry"][0] for c in per_trial])
        oy = _mean([c[k]["odometry"][1] for c in per_trial])
        ax = _mean([c[k]["actual"][0] for c in per_trial])
        ay = _mean([c[k]["actual"][1] for c in per_trial])
        err = _mean([math.dist(c[k]["odometry"], c[k]["actual"]) for c in per_trial])
        name = "end" if k == n - 1 else str(k + 1)
        mark = per_trial[0][k]["mark"]
        rows.append((name, f"({mark[0]:g}, {mark[1]:g})", ox, oy, ax, ay, err))
    over = f"mean over {len(trials)} trials; " if len(trials) > 1 else ""
    return Table(
        "Corners (like the paper's Table III)",
        ("corner", "mark", "odom x [m]", "odom y [m]", "actual x [m]", "actual y [m]", "error [m]"),
        tuple(rows),
        f"{over}paper, after all its calibrations: end (-0.47, 0.38) against (0, 0)",
    )


def heading_table(trials: list[Any]) -> Table | None:
    """The heading trials: true and estimated heading change of every turn [deg]."""
    rows = []
    for t in trials:
        for p in t.metrics["phases"]:
            if p["kind"] == "turn":
                err = p["estimated_deg"] - p["actual_deg"]
                rows.append((t.trial + 1, p["actual_deg"], p["estimated_deg"], err))
    if not rows:
        return None
    mean = (
        "mean",
        _mean([r[1] for r in rows]),
        _mean([r[2] for r in rows]),
        _mean([r[3] for r in rows]),
    )
    return Table(
        "Heading trials (like the paper's five 90-degree turns)",
        ("trial", "actual [deg]", "estimated [deg]", "error [deg]"),
        (*rows, mean),
        "paper, before its heading gain: 20, 22, 30, 32, 36 deg (mean 28) for a true 90",
    )


def rpm_table(trials: list[Any]) -> Table | None:
    """Table I: true (tachometer) and encoder rpm per stand step (mean over trials)."""
    steps = [[p for p in t.metrics["phases"] if p["kind"] == "stand"] for t in trials]
    if not steps or not steps[0]:
        return None
    rows = []
    for k, first in enumerate(steps[0]):
        col = [s[k] for s in steps if len(s) > k]
        rows.append(
            (
                first["command_rpm"],
                _mean([p["true_rpm"][1] for p in col]),
                _mean([p["encoder_rpm"][1] for p in col]),
                _mean([p["true_rpm"][0] for p in col]),
                _mean([p["encoder_rpm"][0] for p in col]),
            )
        )
    return Table(
        "Encoder against true wheel rpm on the stand (like the paper's Table I)",
        ("command [rpm]", "true R [rpm]", "encoder R [rpm]", "true L [rpm]", "encoder L [rpm]"),
        tuple(rows),
        "paper (tachometer: right, left encoder): 33: 33, 33; 53: 54, 55; 72: 74, 75; "
        "92: 94, 95; 114: 118, 118; 137: 141, 142",
    )


def wheel_speed_table(trials: list[Any]) -> Table | None:
    """Table II: right and left encoder wheel speed per measured straight run [rad/s]."""
    runs = [[p for p in t.metrics["phases"] if p["kind"] == "wheels"] for t in trials]
    if not runs or not runs[0]:
        return None
    rows = []
    for k, first in enumerate(runs[0]):
        col = [r[k] for r in runs if len(r) > k]
        right = _mean([p["encoder_rad_s"][1] for p in col])
        left = _mean([p["encoder_rad_s"][0] for p in col])
        diff = None if right is None or left is None else right - left
        rows.append(
            (
                first["label"],
                right,
                left,
                diff,
                _mean([p["true_rad_s"][1] for p in col]),
                _mean([p["true_rad_s"][0] for p in col]),
            )
        )
    return Table(
        "Right against left wheel speed driving straight (like the paper's Table II)",
        (
            "run",
            "encoder R [rad/s]",
            "encoder L [rad/s]",
            "R - L [rad/s]",
            "true R [rad/s]",
            "true L [rad/s]",
        ),
        tuple(rows),
        "paper (right, left): 0.15, 0.15; 0.66, 0.64; 1.33, 1.34; 1.52, 1.57; 1.63, 1.66; "
        "1.81, 1.71",
    )


def build_tables(scenario: Any, trials: list[Any]) -> dict[str, Table]:
    """Every table that applies to the run's trials, by key."""
    del scenario
    out = {}
    for key, build in (
        ("corners", corner_table),
        ("heading", heading_table),
        ("rpm", rpm_table),
        ("wheel_speed", wheel_speed_table),
    ):
        table = build(trials)
        if table is not None:
            out[key] = table
    return out
