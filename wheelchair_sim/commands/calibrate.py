"""``wheelchair-sim calibrate``: the paper's calibrations, fitted on the twin, as a profile file.

The paper's procedure, step by step: the wheels free on a stand at the tachometer speeds
(``tachometer-sweep``) give each wheel's rpm map (true rpm against encoder rpm, least squares);
then five in-place turns to a true 90 degrees (``turn-90``), estimated with that rpm map and no
heading gain, give the heading gain (mean true turn over mean estimated turn). The profile
written is the base profile with both fits; ``wheelchair-sim run --profile FILE`` uses it.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from wheelchair_sim.commands.run import Progress, add_common, parse_set, positive_int

NAME = "calibrate"
HELP = (
    "Fit the rpm map (tachometer-sweep) and the heading gain (turn-90) on the twin and write "
    "a profile TOML that `run --profile FILE` accepts."
)
ORDER = 30


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``calibrate``."""
    add_common(parser, profile_default="default")
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("calibrated.toml"),
        help="profile file to write (default: calibrated.toml in the current folder)",
    )
    parser.add_argument(
        "--trials", type=positive_int, help="turn trials (default: turn-90's, five)"
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a key of both scenarios, e.g. --set chair.occupant_mass_kg=95",
    )


def _rpm_columns(result) -> tuple[list[float], ...]:
    rows = result.tables["rpm"].rows
    # columns: command, true R, encoder R, true L, encoder L
    return [r[3] for r in rows], [r[4] for r in rows], [r[1] for r in rows], [r[2] for r in rows]


def check_out(out: Path) -> None:
    """Fail before any simulation when the profile cannot be written to ``out``.

    Raises:
        ConfigError: ``out`` is a folder, is not a ``.toml`` file, or its folder cannot be made.
    """
    from odometry.errors import ConfigError

    if out.is_dir():
        raise ConfigError(f"--out {out}: is a folder; give a file, e.g. {out / 'calibrated.toml'}")
    if out.suffix != ".toml":
        # `run --profile paper` means the shipped profile, so a profile file needs its suffix.
        raise ConfigError(f"--out {out}: must be a .toml file name")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"--out {out}: cannot create its folder: {exc.strerror or exc}") from None


def run(args: argparse.Namespace) -> int:
    """Run both calibration scenarios, fit, write and re-load the profile."""
    import tomli_w

    from odometry.calibration import fit_heading_gain, fit_rpm_map, rpm_map_from_fits
    from odometry.errors import ConfigError
    from odometry.profile import load_profile, profile_to_toml_dict
    from odometry.stages import HeadingGain
    from wheelchair_sim.runner import run_scenario
    from wheelchair_sim.scenario import load_scenario

    overrides = parse_set(args.set)
    if args.encoders:
        overrides["encoders.preset"] = args.encoders
    base = load_profile(args.profile)
    check_out(args.out)

    sweep = load_scenario("tachometer-sweep", overrides)
    swept = run_scenario(sweep, profile=base, seed=args.seed, jobs=1)
    true_l, enc_l, true_r, enc_r = _rpm_columns(swept)
    left, right = fit_rpm_map(true_l, enc_l), fit_rpm_map(true_r, enc_r)
    stage1 = dataclasses.replace(
        base, rpm_map=rpm_map_from_fits(left, right), heading_gain=HeadingGain(1.0)
    )

    turns = load_scenario("turn-90", overrides)
    n = args.trials or turns.trials
    turned = run_scenario(
        turns, profile=stage1, trials=n, seed=args.seed, jobs=args.jobs, progress=Progress(n)
    )
    rows = [r for r in turned.tables["heading"].rows if r[0] != "mean"]
    heading = fit_heading_gain([r[1] for r in rows], [r[2] for r in rows])

    name = args.out.stem
    profile = dataclasses.replace(
        stage1,
        name=name,
        heading_gain=HeadingGain(heading.gain),
        description=f"{base.name} profile calibrated on the twin by wheelchair-sim calibrate "
        f"(encoders {sweep.encoder_preset}, seed {swept.seed})",
    )
    lines = [
        f"# Written by `wheelchair-sim calibrate` from the {base.name} profile.",
        f"# rpm map (tachometer-sweep, {len(true_l)} steps): left true = {left.gain:.6f} x "
        f"encoder {left.offset_rpm:+.4f} rpm (rms {left.rms_rpm:.4f} rpm), right "
        f"{right.gain:.6f} x {right.offset_rpm:+.4f} rpm (rms {right.rms_rpm:.4f} rpm)",
        f"# heading gain (turn-90, {len(rows)} turns): {heading.mean_actual_deg:.3f} / "
        f"{heading.mean_estimated_deg:.3f} deg = {heading.gain:.6f}",
        "",
    ]
    try:
        args.out.write_text(
            "\n".join(lines) + tomli_w.dumps(profile_to_toml_dict(profile)), "utf-8"
        )
    except OSError as exc:
        raise ConfigError(f"--out {args.out}: cannot write: {exc.strerror or exc}") from None
    load_profile(args.out)  # what `run --profile` will do: fail here, not there

    print(swept.tables["rpm"].format())
    for side, fit in (("left", left), ("right", right)):
        res = ", ".join(f"{r:+.3f}" for r in fit.residuals_rpm)
        print(
            f"{side} rpm map: true = {fit.gain:.5f} x encoder {fit.offset_rpm:+.3f} rpm; "
            f"residuals [rpm] {res} (rms {fit.rms_rpm:.3f})"
        )
    print()
    print(turned.tables["heading"].format())
    res = ", ".join(f"{r:+.2f}" for r in heading.residuals_deg)
    print(
        f"heading gain: {heading.mean_actual_deg:.2f} / {heading.mean_estimated_deg:.2f} deg "
        f"= {heading.gain:.5f}; residuals after the gain [deg] {res}"
    )
    print(
        f"wrote {args.out}: use it with `wheelchair-sim run SCENARIO --profile {args.out}`",
        file=sys.stderr,
    )
    return 0
