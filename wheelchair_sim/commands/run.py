"""``wheelchair-sim run SCENARIO``: run a scenario headless and write its outputs."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

NAME = "run"
HELP = (
    "Run a scenario headless: print the corner table and end-point error, write metrics.json, "
    "TUM trajectories, a path plot and a Rerun recording."
)
ORDER = 20


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def seed_int(text: str) -> int:
    """An argparse type: a whole number >= 0."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be at least 0, got {value}")
    return value


def parse_set(items: list[str]) -> dict:
    """``KEY=VALUE`` overrides, the value read as TOML (``80``, ``true``, ``[[1, 0]]``) or text.

    Raises:
        ConfigError: An item without ``=``.
    """
    import tomllib

    from odometry.errors import ConfigError

    out = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE, e.g. chair.occupant_mass_kg=80")
        try:
            value = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            value = text
        out[key.strip()] = value
    return out


def add_common(parser: argparse.ArgumentParser, profile_default: str | None = None) -> None:
    """Options shared by ``run`` and ``calibrate``: profile, seed, jobs, encoders."""
    parser.add_argument(
        "--profile",
        default=profile_default,
        help="odometry profile: paper, default or a profile TOML file (default: "
        f"{profile_default or 'the scenario' + chr(39) + 's'})",
    )
    parser.add_argument(
        "--encoders",
        help="encoder preset instead of the scenario's: ideal, realistic, paper-chair",
    )
    parser.add_argument("--seed", type=seed_int, help="base seed (default: the scenario's)")
    parser.add_argument(
        "--jobs",
        type=positive_int,
        help="worker processes for the trials (default: every core; 1 runs in this process)",
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``run``."""
    parser.add_argument("scenario", help="a scenario name (see `wheelchair-sim list`) or a file")
    add_common(parser)
    parser.add_argument("--trials", type=positive_int, help="trials (default: the scenario's)")
    parser.add_argument(
        "--out",
        type=Path,
        help="output folder (default: runs/<scenario>-<YYYYmmdd-HHMMSS> under the current folder)",
    )
    parser.add_argument(
        "--json",
        action="store_true",
        help="print the results as JSON on stdout (the content of metrics.json) and nothing else",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scenario key, e.g. --set chair.occupant_mass_kg=95 (repeatable)",
    )
    parser.add_argument(
        "--no-recording", action="store_true", help="do not write the Rerun .rrd recording"
    )


class Progress:
    """A progress bar on stderr for multi-trial runs (one line per 10% when not a terminal)."""

    def __init__(self, total: int, label: str = "trials") -> None:
        self.total = total
        self.label = label
        self.start = time.perf_counter()
        self.tty = sys.stderr.isatty()
        self._last_tenth = -1

    def __call__(self, done: int, total: int) -> None:
        """Report ``done`` of ``total`` trials finished."""
        if total <= 1:
            return
        elapsed = time.perf_counter() - self.start
        filled = round(20 * done / total)
        line = f"{self.label} [{'#' * filled}{'.' * (20 - filled)}] {done}/{total} {elapsed:.1f} s"
        if self.tty:
            end = "\n" if done == total else ""
            print(f"\r{line}", end=end, file=sys.stderr, flush=True)
        elif (tenth := 10 * done // total) != self._last_tenth:
            self._last_tenth = tenth
            print(line, file=sys.stderr, flush=True)


def default_out_dir(name: str) -> Path:
    """``runs/<scenario>-<YYYYmmdd-HHMMSS>`` in the current folder (a suffix if it exists)."""
    base = Path("runs") / f"{name}-{time.strftime('%Y%m%d-%H%M%S')}"
    path, n = base, 1
    while path.exists():
        n += 1
        path = base.with_name(f"{base.name}-{n}")
    return path


class RecordingError(Exception):
    """The bridge raised while writing the recording (the run's other outputs exist)."""


def write_rrd(out: Path, result: object) -> Path | None:
    """Write the Rerun recording through the bridge, if the bridge is installed."""
    import importlib.util

    if importlib.util.find_spec("wheelchair_sim.rerun_bridge") is None:
        print(
            "note: no Rerun recording (wheelchair_sim.rerun_bridge not available)", file=sys.stderr
        )
        return None
    from wheelchair_sim.rerun_bridge import write_recording

    try:
        path = write_recording(out / f"{result.scenario.name}.rrd", result, trial=0)
    except Exception as exc:  # the other outputs are written; say why this one is missing
        print(f"warning: Rerun recording failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        raise RecordingError from exc
    if path is None:
        print("note: no Rerun recording (RERUN=off)", file=sys.stderr)
    return path


def run(args: argparse.Namespace) -> int:
    """Run the scenario, print the report (or JSON) and write the outputs."""
    import json

    from wheelchair_sim import outputs
    from wheelchair_sim.runner import run_scenario
    from wheelchair_sim.scenario import load_scenario

    overrides = parse_set(args.set)
    if args.encoders:
        overrides["encoders.preset"] = args.encoders
    scenario = load_scenario(args.scenario, overrides)
    trials = args.trials or scenario.trials
    result = run_scenario(
        scenario,
        profile=args.profile,
        trials=trials,
        seed=args.seed,
        jobs=args.jobs,
        progress=Progress(trials),
    )
    out = args.out or default_out_dir(scenario.name)
    files = outputs.write_outputs(result, out)
    failed = False
    if not args.no_recording:
        try:
            rrd = write_rrd(out, result)
        except RecordingError:
            failed, rrd = True, None
        if rrd is not None:
            files["recording"] = rrd
    if args.json:
        doc = outputs.metrics_document(result)
        doc["out_dir"] = str(out)
        print(json.dumps(doc, indent=2, allow_nan=False))
    else:
        print(outputs.format_report(result))
        tums = sum(1 for p in files.values() if p.suffix == ".tum")
        names = [files[k].name for k in ("metrics", "plot", "recording") if k in files]
        print(f"outputs in {out}/: {', '.join(names)}, {tums} TUM trajectories")
    return 1 if failed else 0
