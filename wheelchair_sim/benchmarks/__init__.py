"""Benchmarks run by ``wheelchair-sim bench NAME``; they print their figures, never assert.

A module here defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``,
like a command module. Figures that are compared are measured as ratios in the same run.
"""
