"""Wheel odometry for a differential-drive chair: numpy and the standard library only.

This package runs on the chair's computer; it must never import mujoco, gymnasium, rerun or
serial (a test proves it).
"""

from odometry.errors import ConfigError
from odometry.geometry import ChairGeometry
from odometry.kinematics import forward, inverse
from odometry.samples import EncoderSample

__all__ = ["ChairGeometry", "ConfigError", "EncoderSample", "forward", "inverse"]
