"""``wheelchair-sim paper`` on a shortened run: its structure and the paper's numbers.

The paper's values are read here from the CSV files with the csv module, independently of
``odometry.paper_data``; the hypotheses are checked against what a heading gain must do.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
from pathlib import Path

import pytest

pytest.importorskip("mujoco")
from wheelchair_sim.cli import main

DATA = Path(__file__).resolve().parents[2] / "odometry" / "data"
TRIALS = 2


def read_csv(name: str) -> list[dict[str, str]]:
    with open(DATA / name, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def outcome(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("paper")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["paper", "--trials", str(TRIALS), "--jobs", "1", "--json", "--out", str(out)])
    assert code == 0
    return json.loads(buf.getvalue()), out


def test_table1_paper_values_are_the_csv(outcome):
    report, _ = outcome
    rows = read_csv("table1_tachometer_rpm.csv")
    assert [r["tachometer_rpm"] for r in report["table1"]] == [
        float(r["tachometer_rpm"]) for r in rows
    ]
    assert [r["paper_right_rpm"] for r in report["table1"]] == [
        float(r["right_encoder_rpm"]) for r in rows
    ]
    assert [r["paper_left_rpm"] for r in report["table1"]] == [
        float(r["left_encoder_rpm"]) for r in rows
    ]
    for r in report["table1"]:
        # The stand holds each tachometer speed: the twin's true rpm is that speed.
        assert r["twin_true_rpm"] == pytest.approx(r["tachometer_rpm"], abs=0.5)
        assert math.isfinite(r["twin_right_rpm"]) and math.isfinite(r["twin_left_rpm"])


def test_table2_paper_values_are_the_csv(outcome):
    report, _ = outcome
    rows = read_csv("table2_wheel_speed_rad_s.csv")
    assert len(report["table2"]) == len(rows) == 6
    for mine, theirs in zip(report["table2"], rows, strict=True):
        assert mine["paper_right_rad_s"] == float(theirs["right_wheel_rad_s"])
        assert mine["paper_left_rad_s"] == float(theirs["left_wheel_rad_s"])
        assert mine["twin_right_rad_s"] > 0 and mine["twin_left_rad_s"] > 0


def test_turn_trials_and_hypotheses(outcome):
    report, _ = outcome
    turns = report["turns"]
    paper = [
        float(r["estimated_heading_deg_before_gain"]) for r in read_csv("heading_trials_deg.csv")
    ]
    assert turns["paper"]["trials_deg"] == paper
    # (20 + 22 + 30 + 32 + 36) / 5 = 28; gain 90 / 28 = 3.2142857.
    assert turns["paper"]["mean_deg"] == pytest.approx(28.0)
    assert turns["paper"]["heading_gain"] == pytest.approx(90 / 28, abs=1e-4)
    hyp = turns["hypotheses"]
    assert set(hyp) == {"none", "a", "b", "a+b"}
    for h in hyp.values():
        assert len(h["trials_deg"]) == TRIALS
        assert isinstance(h["lands_near_paper"], bool)
    # A heading gain multiplies every heading increment, so the heading change of a trial
    # scales by it exactly: (b) is the no-loss estimate over pi, (a)+(b) is (a) over pi.
    for plain, lossy in (("none", "b"), ("a", "a+b")):
        for x, y in zip(hyp[plain]["trials_deg"], hyp[lossy]["trials_deg"], strict=True):
            assert y == pytest.approx(x / math.pi, abs=2e-4)
    # With nothing lost, a true 90-degree turn reads within a few degrees of 90 (scrub and the
    # encoders' few-percent scale error), far from the paper's 28.
    assert turns["truth"]["mean_deg"] == pytest.approx(90.0, abs=1.0)
    assert hyp["none"]["mean_deg"] == pytest.approx(90.0, abs=5.0)
    assert not hyp["none"]["lands_near_paper"]


def test_square_end_points(outcome):
    report, _ = outcome
    sq = report["square"]
    rows = read_csv("table3_square_path_m.csv")
    end = rows[-1]
    assert sq["paper"]["end_dx_m"] == float(end["odometry_x_m"]) - float(end["actual_x_m"])
    assert sq["paper"]["end_dy_m"] == float(end["odometry_y_m"]) - float(end["actual_y_m"])
    # hypot(0.47, 0.38) = 0.6044
    assert sq["paper"]["end_norm_m"] == pytest.approx(0.6044, abs=1e-4)
    assert {"paper", "default"} <= set(sq["twin"])
    for variant in sq["twin"].values():
        # Four marks of the square, each reached.
        assert len(variant["corners"]) == 4
        assert variant["end_norm_m"] == pytest.approx(
            math.hypot(variant["end_dx_m"], variant["end_dy_m"]), abs=1e-3
        )
        # The driver steers by ground truth: every actual corner is on its mark.
        for c, mark in zip(variant["corners"], [(6, 0), (6, 6), (0, 6), (0, 0)], strict=True):
            assert math.dist(c["actual"], mark) < 0.1
    # The paper profile's gain of 3.21 on top of the 90 deg per corner: (b) restores it.
    assert sq["twin"]["paper"]["heading_gain"] == pytest.approx(90 / 28, abs=1e-4)
    assert sq["twin"]["paper+b"]["heading_gain"] == pytest.approx(90 / 28 / math.pi, abs=1e-4)


def test_out_files_and_text(outcome):
    report, out = outcome
    assert json.loads((out / "paper.json").read_text("utf-8")) == report
    text = (out / "paper.txt").read_text("utf-8")
    for heading in ("Table I", "Table II", "Turn trials", "Table III", "Where they differ"):
        assert heading in text
    assert report["differences"] and all(isinstance(n, str) for n in report["differences"])
