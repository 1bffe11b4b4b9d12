"""``wheelchair-sim bench NAME``: run a benchmark and print its figures."""

from __future__ import annotations

import argparse
import importlib
import pkgutil

from wheelchair_sim import benchmarks

NAME = "bench"
HELP = "Run a benchmark (odometry, twin, decoder, env) and print its figures."
ORDER = 90


def _modules() -> dict:
    found = {}
    for info in pkgutil.iter_modules(benchmarks.__path__):
        mod = importlib.import_module(f"{benchmarks.__name__}.{info.name}")
        if hasattr(mod, "NAME"):
            found[mod.NAME] = mod
    return dict(sorted(found.items()))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add one sub-subcommand per benchmark module."""
    sub = parser.add_subparsers(dest="benchmark", metavar="NAME", required=True)
    for name, mod in _modules().items():
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(_bench=mod.run)


def run(args: argparse.Namespace) -> int:
    """Run the chosen benchmark."""
    return int(args._bench(args) or 0)
