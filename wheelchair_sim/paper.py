"""The paper's experimental section re-run in the twin, its numbers beside the twin's.

:func:`run_paper` runs, with the ``paper-chair`` encoder preset, the tachometer sweep (Table I),
the wheel discrepancy runs (Table II), the 90-degree turn trials and the 6 x 6 m square
(Table III), under the ``paper`` and ``default`` profiles, and tests DESIGN.md's two hypotheses
for the paper's low turn estimates (mean 28 degrees for a true 90) and its heading gain of 3.2:

- (a) speed sampling: the ``paper`` profile's 1 s updates of window-sampled wheel speeds;
- (b) a factor of pi lost in the heading path (rpm to rad/s as rpm x 2/60), modelled as the
  heading-gain stage set to :data:`PI_LOSS_GAIN` (an experiment, not a calibration).

The encoder streams are simulated once per scenario; the turn trials are re-estimated from the
same streams under each hypothesis (``odometry.batch.estimate_batch``), so the hypotheses differ
only in the odometry. ``wheelchair-sim paper`` prints the result beside the paper's numbers.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from odometry import paper_data
from odometry.stages import HeadingGain

#: Heading-gain value that models hypothesis (b): rpm -> rad/s as rpm x 2/60 instead of 2 pi/60.
PI_LOSS_GAIN = 1.0 / math.pi
#: The encoder preset derived from the paper's Tables I and II.
ENCODERS = "paper-chair"
#: The hypotheses for the turn trials: (profile, heading gain, what it models).
HYPOTHESES: dict[str, tuple[str, float | None, str]] = {
    "none": ("default", 1.0, "counts integrated every 20 ms, nothing lost"),
    "a": ("paper", 1.0, "(a) wheel speed sampled over 0.1 s once a second, held 1 s"),
    "b": ("default", PI_LOSS_GAIN, "(b) factor pi lost in the heading path, counts integrated"),
    "a+b": ("paper", PI_LOSS_GAIN, "(a) and (b) together"),
}


def _f(x: Any) -> float | None:
    return None if x is None or not math.isfinite(float(x)) else round(float(x), 4)


def _run(name: str, profile: Any, trials: int | None, seed: int, jobs: int, overrides: dict):
    from wheelchair_sim.runner import run_scenario
    from wheelchair_sim.scenario import load_scenario

    scenario = load_scenario(name, {"encoders.preset": ENCODERS, **overrides.get(name, {})})
    return run_scenario(scenario, profile=profile, trials=trials, seed=seed, jobs=jobs)


def _table1(seed: int, jobs: int, overrides: dict) -> list[dict]:
    paper = paper_data.table1_tachometer_rpm()
    rows = _run("tachometer-sweep", "default", 1, seed, jobs, overrides).tables["rpm"].rows
    # Encoder rpm there is counts differenced over each step: independent of the profile.
    return [
        {
            "tachometer_rpm": float(tach),
            "paper_right_rpm": float(pr),
            "paper_left_rpm": float(pl),
            "twin_true_rpm": _f(row[1]),
            "twin_right_rpm": _f(row[2]),
            "twin_left_rpm": _f(row[4]),
        }
        for tach, pr, pl, row in zip(
            paper.tachometer_rpm,
            paper.right_encoder_rpm,
            paper.left_encoder_rpm,
            rows,
            strict=False,
        )
    ]


def _table2(seed: int, jobs: int, overrides: dict) -> list[dict]:
    right, left = paper_data.table2_wheel_speed_rad_s()
    rows = _run("wheel-discrepancy", "default", 1, seed, jobs, overrides).tables["wheel_speed"].rows
    return [
        {
            "paper_right_rad_s": float(pr),
            "paper_left_rad_s": float(pl),
            "twin_right_rad_s": _f(row[1]),
            "twin_left_rad_s": _f(row[2]),
        }
        for pr, pl, row in zip(right, left, rows, strict=False)
    ]


def _settled_turn_deg(traj: Any) -> float:
    """Heading change over a whole trial [deg]: read after the chair has stopped."""
    return math.degrees(float(traj.heading_unwrapped[-1] - traj.heading_unwrapped[0]))


def _stats(values: list[float]) -> dict:
    v = np.asarray(values, dtype=float)
    return {
        "trials_deg": [_f(x) for x in v],
        "mean_deg": _f(v.mean()),
        "std_deg": _f(v.std(ddof=1)) if len(v) > 1 else 0.0,
        "min_deg": _f(v.min()),
        "max_deg": _f(v.max()),
    }


def _lands_near(twin: dict, paper: dict, n_twin: int, n_paper: int) -> bool:
    """Twin mean within two standard errors of the paper's mean (both samples' spread)."""
    se = math.sqrt(paper["std_deg"] ** 2 / n_paper + twin["std_deg"] ** 2 / n_twin)
    return abs(twin["mean_deg"] - paper["mean_deg"]) <= 2.0 * se


def _turns(trials: int, seed: int, jobs: int, overrides: dict) -> dict:
    from odometry.batch import estimate_batch
    from odometry.profile import load_profile
    from wheelchair_sim.twin import ChairTwin

    run = _run("turn-90", "default", trials, seed, jobs, overrides)
    nominal = ChairTwin(run.variant).nominal_geometry
    paper = _stats(list(paper_data.heading_trials_deg().estimated_deg))
    truth = _stats([_settled_turn_deg(t.truth) for t in run.trials])

    def turns(profile: Any) -> list[float]:
        out = []
        for t in run.trials:
            s = t.samples
            geometry = profile.geometry or nominal
            est = estimate_batch(s.t, s.left_ticks, s.right_ticks, s.epoch, profile, geometry)
            out.append(_settled_turn_deg(est))
        return out

    hypotheses = {}
    for key, (name, gain, what) in HYPOTHESES.items():
        prof = dataclasses.replace(load_profile(name), heading_gain=HeadingGain(gain))
        stats = _stats(turns(prof))
        near = _lands_near(stats, paper, len(run.trials), 5)
        hypotheses[key] = {"profile": name, "heading_gain": gain, "models": what, **stats}
        hypotheses[key]["lands_near_paper"] = near
        lo, hi = paper["min_deg"], paper["max_deg"]
        hypotheses[key]["within_paper_range"] = lo <= stats["min_deg"] and stats["max_deg"] <= hi
    paper_prof = load_profile("paper")
    after_gain = _stats(turns(paper_prof))
    raw_mean = hypotheses["a"]["mean_deg"]
    return {
        "paper": {**paper, "heading_gain": round(90.0 / paper["mean_deg"], 4)},
        "truth": truth,
        "hypotheses": hypotheses,
        "paper_profile_after_gain": {"heading_gain": paper_prof.heading_gain.gain, **after_gain},
        "twin_fitted_gain_paper_profile": _f(truth["mean_deg"] / raw_mean),
    }


def _square(seed: int, jobs: int, overrides: dict) -> dict:
    from odometry.profile import load_profile

    paper = paper_data.table3_square_path_m()
    paper_prof = load_profile("paper")
    variants = {
        "paper": paper_prof,
        # The paper's pipeline if (b) holds: a heading path that loses pi, then its gain 3.2.
        "paper+b": dataclasses.replace(
            paper_prof, heading_gain=HeadingGain(paper_prof.heading_gain.gain * PI_LOSS_GAIN)
        ),
        "default": load_profile("default"),
        # The project's own calibration beside the paper's: default plus the Table I rpm map.
        "default+rpm": dataclasses.replace(load_profile("default"), rpm_map=paper_prof.rpm_map),
    }
    end = paper.odometry_xy_m[-1] - paper.actual_xy_m[-1]
    out: dict[str, Any] = {
        "paper": {
            "corners": [
                {"corner": c, "odometry": [float(x) for x in o], "actual": [float(x) for x in a]}
                for c, o, a in zip(
                    paper.corner, paper.odometry_xy_m, paper.actual_xy_m, strict=True
                )
            ],
            "end_dx_m": float(end[0]),
            "end_dy_m": float(end[1]),
            "end_norm_m": _f(np.hypot(*end)),
        },
        "twin": {},
    }
    for key, prof in variants.items():
        run = _run("square-6x6", prof, 1, seed, jobs, overrides)
        (trial,) = run.trials
        ep = trial.metrics["endpoint_error_m"]
        out["twin"][key] = {
            "heading_gain": _f(prof.heading_gain.gain),
            "corners": [
                {"odometry": [_f(v) for v in c["odometry"]], "actual": [_f(v) for v in c["actual"]]}
                for c in trial.corners
            ],
            "end_dx_m": _f(ep["dx"]),
            "end_dy_m": _f(ep["dy"]),
            "end_norm_m": _f(ep["norm"]),
        }
    return out


def run_paper(
    trials: int = 5,
    seed: int = 0,
    jobs: int | None = None,
    overrides: dict[str, dict] | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict:
    """Run the paper's experiments in the twin and compare.

    Args:
        trials: Number of 90-degree turn trials (the paper ran five).
        seed: Base seed of every scenario.
        jobs: Worker processes per run (default: every core).
        overrides: Per scenario name, dotted-key overrides of its file (to shorten a run).
        progress: Called with the name of each step as it starts.

    Returns:
        Plain data (JSON-ready): ``settings``, ``table1``, ``table2``, ``turns``, ``square``.
    """
    import os

    jobs = jobs or os.cpu_count() or 1
    overrides = overrides or {}
    steps = {
        "table1": lambda: _table1(seed, jobs, overrides),
        "table2": lambda: _table2(seed, jobs, overrides),
        "turns": lambda: _turns(trials, seed, jobs, overrides),
        "square": lambda: _square(seed, jobs, overrides),
    }
    report: dict[str, Any] = {
        "settings": {"encoders": ENCODERS, "trials": trials, "seed": seed, "jobs": jobs}
    }
    for key, step in steps.items():
        if progress:
            progress(key)
        report[key] = step()
    return report


def _pct(value: float, reference: float) -> str:
    return f"{100.0 * (value - reference) / reference:+.1f} %"


def differences(report: dict) -> list[str]:
    """Where the twin and the paper differ and why, one sentence group per experiment."""
    notes = []
    t1 = report["table1"]
    d1 = max(abs(r[f"twin_{s}_rpm"] - r[f"paper_{s}_rpm"]) for r in t1 for s in ("right", "left"))
    notes.append(
        f"Table I: the twin's encoder rpm is within {d1:.1f} rpm of the paper's at every speed. "
        "That is by construction: the paper-chair preset's scale errors are derived from "
        "Table I, so this checks the encoder model, it predicts nothing."
    )
    t2 = report["table2"]
    d2 = max(
        abs(r[f"twin_{s}_rad_s"] - r[f"paper_{s}_rad_s"]) for r in t2 for s in ("right", "left")
    )
    notes.append(
        f"Table II: within {d2:.2f} rad/s of the paper's; the preset's left/right mismatch is "
        "derived from Table II, so again by construction. The twin measures counts over 3 s of "
        "each run; the paper's single readings also carry its speed sampling."
    )
    tr = report["turns"]
    hyp, paper, truth = tr["hypotheses"], tr["paper"], tr["truth"]
    near = [k for k in ("a", "b", "a+b") if hyp[k]["lands_near_paper"]]
    verdict = (
        "none of them lands near the paper's"
        if not near
        else "lands near the paper's: " + ", ".join(f"({k})" for k in near)
    )
    notes.append(
        f"Turn trials: a true {truth['mean_deg']:.1f} deg turn is estimated as "
        f"{hyp['none']['mean_deg']:.1f} deg with counts integrated; the paper's raw mean is "
        f"{paper['mean_deg']:.0f} deg (range {paper['min_deg']:.0f}-{paper['max_deg']:.0f}). "
        f"(a) speed sampling alone gives {hyp['a']['mean_deg']:.1f} deg "
        f"(range {hyp['a']['min_deg']:.1f}-{hyp['a']['max_deg']:.1f}): scatter, no factor 3. "
        f"(b) the pi loss gives {hyp['b']['mean_deg']:.1f} deg, (a)+(b) "
        f"{hyp['a+b']['mean_deg']:.1f} deg (range {hyp['a+b']['min_deg']:.1f}-"
        f"{hyp['a+b']['max_deg']:.1f}). Mean within two standard errors: {verdict}."
    )
    if hyp["a+b"]["std_deg"] < paper["std_deg"]:
        notes.append(
            f"The paper's scatter (std {paper['std_deg']:.1f} deg) is larger than speed sampling "
            f"gives in the twin (std {hyp['a+b']['std_deg']:.1f} deg with (a)+(b)): the rest "
            "would come from how each turn was driven and read, which the scenario holds fixed "
            "(the same closed-loop turn, only its start time varies)."
        )
    after = tr["paper_profile_after_gain"]
    notes.append(
        f"Heading gain: the paper fits 90/{paper['mean_deg']:.0f} = {paper['heading_gain']:.2f}. "
        f"The same fit on the twin's raw paper-profile turns gives "
        f"{tr['twin_fitted_gain_paper_profile']:.2f}, because the twin loses no pi; the "
        f"paper's gain applied to them reads {after['mean_deg']:.0f} deg for a true 90."
    )
    sq = report["square"]
    tw = sq["twin"]
    notes.append(
        f"Square, paper profile as shipped: the end is {tw['paper']['end_norm_m']:.2f} m off "
        f"against the paper's {sq['paper']['end_norm_m']:.2f} m; its gain "
        f"{tw['paper']['heading_gain']:.2f} over-rotates every corner. With the pi loss of (b) "
        f"before the gain (net gain {tw['paper+b']['heading_gain']:.3f}), the twin ends "
        f"({tw['paper+b']['end_dx_m']:+.2f}, {tw['paper+b']['end_dy_m']:+.2f}) m off, "
        f"{tw['paper+b']['end_norm_m']:.2f} m, against the paper's "
        f"({sq['paper']['end_dx_m']:+.2f}, {sq['paper']['end_dy_m']:+.2f}) m."
    )
    closer = sq["paper"]["end_norm_m"] - tw["default"]["end_norm_m"]
    notes.append(
        f"Square, default profile: {tw['default']['end_norm_m']:.2f} m off, "
        f"{abs(closer):.2f} m {'closer to' if closer > 0 else 'further from'} the start than "
        "the paper's end."
    )
    notes.append(
        f"Square, default profile with the Table I rpm map: "
        f"{tw['default+rpm']['end_norm_m']:.2f} m off. Table I corrects the common scale of "
        "both wheels; the heading on the square also depends on their left/right mismatch "
        "(Table II) and the tyre scrub in the turns, which that map does not touch."
    )
    leg_paper = sq["paper"]["corners"][1]["odometry"][0]
    leg_twin = tw["paper+b"]["corners"][0]["odometry"][0]
    notes.append(
        f"First leg: the paper's odometry reads {leg_paper:.2f} m for 6 m "
        f"({_pct(leg_paper, 6.0)}), the twin's {leg_twin:.2f} m ({_pct(leg_twin, 6.0)}). The "
        "twin's wheels roll at their nominal radius without slip; a shortfall like the "
        "paper's needs an effective wheel radius that much above the nominal 0.15 m, or lost "
        "counts, which the twin does not model."
    )
    return notes
