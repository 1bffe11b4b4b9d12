"""``python -m odometry.bench``: streaming vs. batch estimator speed on a synthetic stream.

Prints, per profile, the streaming estimator's samples per second (one ``update`` call per
sample, the stream built beforehand), the batch estimator's samples per second (best of a few
runs) and their ratio, all measured in the same run. Never asserts; the targets are 200,000
samples/s streaming (1,000x a fast serial stream) and 10 million samples/s batch.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from collections.abc import Sequence

import numpy as np

from odometry.batch import estimate_batch
from odometry.estimator import OdometryEstimator
from odometry.profile import Profile, load_profile
from odometry.samples import EncoderSample
from odometry.stages import UpdateInterval
from odometry.synthetic import samples_from_arrays, sweeping_stream


def _time_streaming(samples: list[EncoderSample], profile: Profile) -> tuple[float, int]:
    est = OdometryEstimator(profile)
    update = est.update
    start = time.perf_counter()
    for sample in samples:
        update(sample)
    return time.perf_counter() - start, est.stats.updates


def _time_batch(arrays: tuple[np.ndarray, ...], profile: Profile, repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        estimate_batch(*arrays, profile)
        best = min(best, time.perf_counter() - start)
    return best


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options shared by ``python -m odometry.bench`` and ``wheelchair-sim bench odometry``."""
    parser.add_argument("--samples", type=int, default=1_000_000, help="stream length [-]")
    parser.add_argument("--rate", type=float, default=1000.0, help="sample rate [Hz]")
    parser.add_argument(
        "--profiles",
        nargs="+",
        default=["paper", "default"],
        help="profiles to run (names or TOML paths); 'default' also runs at every sample",
    )
    parser.add_argument("--repeats", type=int, default=3, help="batch runs, best one kept")


def run(args: argparse.Namespace) -> int:
    """Run the benchmark and print one line per profile."""
    arrays = sweeping_stream(args.samples, args.rate)
    samples = samples_from_arrays(*arrays)
    runs: list[tuple[str, Profile]] = []
    for name in args.profiles:
        profile = load_profile(name)
        runs.append((name, profile))
        if name == "default":
            every = dataclasses.replace(profile, update=UpdateInterval(0.0))
            runs.append(("default, every sample", every))
    n = len(samples)
    print(
        f"odometry benchmark: {n:,} samples at {args.rate:g} Hz ({n / args.rate:,.0f} s of driving)"
    )
    print(
        f"{'profile':<24}{'updates':>10}{'streaming/s':>16}{'batch/s':>16}{'batch/streaming':>17}"
    )
    for label, profile in runs:
        stream_s, updates = _time_streaming(samples, profile)
        batch_s = _time_batch(arrays, profile, args.repeats)
        s_rate, b_rate = n / stream_s, n / batch_s
        print(f"{label:<24}{updates:>10,}{s_rate:>16,.0f}{b_rate:>16,.0f}{b_rate / s_rate:>16.1f}x")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m odometry.bench``."""
    parser = argparse.ArgumentParser(prog="python -m odometry.bench", description=__doc__)
    add_arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
