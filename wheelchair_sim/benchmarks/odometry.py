"""``wheelchair-sim bench odometry``: streaming vs. batch odometry speed (``odometry.bench``)."""

from __future__ import annotations

import argparse

from odometry import bench

NAME = "odometry"
HELP = "Streaming and batch odometry samples per second on a long synthetic stream."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``python -m odometry.bench``."""
    bench.add_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the odometry benchmark and print its table."""
    return bench.run(args)
