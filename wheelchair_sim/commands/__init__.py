"""Subcommands of ``wheelchair-sim``, discovered by :mod:`wheelchair_sim.cli`.

A module here defines ``NAME`` (the subcommand), ``HELP`` (one line), optional ``ORDER`` (its
place in ``--help``, default 50), ``add_arguments(parser)`` and ``run(args) -> int``. Keep module
level imports light: import mujoco, rerun, gymnasium or serial inside ``run``.
"""
