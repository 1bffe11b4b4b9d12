"""Shared helpers of the twin tests: the paper's motor numbers and a stepping loop."""

from __future__ import annotations

import math

from odometry.samples import EncoderSample
from wheelchair_sim.twin import ChairTwin

#: Motor numbers of the paper (24 V, 150 W at the rated 106 rpm) and the README's no-load speed.
SUPPLY_V = 24.0
RATED_RAD_S = 106 * 2 * math.pi / 60
RATED_NM = 150.0 / RATED_RAD_S  # P = tau omega: 13.5 N m
NO_LOAD_RAD_S = 140 * 2 * math.pi / 60
MOTOR_K = SUPPLY_V / NO_LOAD_RAD_S  # back-EMF at no load equals the supply
MOTOR_R = MOTOR_K * (SUPPLY_V - MOTOR_K * RATED_RAD_S) / RATED_NM  # V = I R + K omega, I = tau / K
MAX_TORQUE_NM = 30.0
WHEEL_RADIUS_M = 0.15
G = 9.81


def run(twin: ChairTwin, seconds: float) -> list[EncoderSample]:
    """Step the twin for a duration [s]; the samples it latched."""
    samples: list[EncoderSample] = []
    for _ in range(round(seconds / twin.control_dt)):
        samples += twin.step()
    return samples


def motor_speed_at_load(load_nm: float, damping: float = 0.0) -> float:
    """Speed [rad/s] where the 24 V motor law meets a load tau = load + damping * omega.

    At full voltage tau = (K/R)(V - K omega); solve for omega.
    """
    return (MOTOR_K / MOTOR_R * SUPPLY_V - load_nm) / (MOTOR_K**2 / MOTOR_R + damping)
