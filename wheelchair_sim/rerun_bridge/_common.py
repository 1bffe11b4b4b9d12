"""Names and the column helper shared by the bridge's modules."""

from __future__ import annotations

from typing import Any

import numpy as np

#: Application id of every recording the project writes.
APP_ID = "wheelchair-sim"
#: The one timeline: device / simulation time [s], stored as a duration.
TIMELINE = "time"
#: Paths and arrows are drawn this far above the floor so the floor does not hide them [m].
PATH_LIFT_M = 0.01
#: Length of the arrow that shows an estimated pose [m].
ARROW_LENGTH_M = 0.5


def times(t: Any) -> np.ndarray:
    """Seconds as ``timedelta64[ns]``, rounded to whole nanoseconds.

    Rerun truncates float durations (half the samples would land 1 ns early, FACTS.md), and
    reads integer arrays as seconds, so the conversion is done here, once.
    """
    return np.round(np.asarray(t, dtype=float) * 1e9).astype(np.int64).astype("timedelta64[ns]")


def send(rec: Any, entity: str, t: Any, columns: Any) -> None:
    """``send_columns`` on the time timeline; ``t`` in seconds [s]."""
    import rerun as rr

    rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, duration=times(t))], columns=columns)


def blueprint() -> Any:
    """The default layout embedded in every recording: 3D view left, plots and events right."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="chair and paths"),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="wheel_speeds", name="true wheel speeds [rad/s]"),
                rrb.TimeSeriesView(origin="errors/position_m", name="position error [m]"),
                rrb.TimeSeriesView(origin="errors/heading_deg", name="heading error [deg]"),
                rrb.TextLogView(origin="events", name="events"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )
