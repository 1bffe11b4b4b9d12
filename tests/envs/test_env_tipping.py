"""Tipping over ends the episode: a door sill at the foot of a steep ramp, hit at full speed."""

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
pytest.importorskip("mujoco")

from wheelchair_sim.envs import ENV_ID, register_envs  # noqa: E402

register_envs()
FULL_AHEAD = np.array([1.0, 0.0], dtype=np.float32)
#: A 1:5 ramp (0.2 rad, 11.5 degrees) falling towards +x, the direction the chair starts in.
DOWNHILL = -0.2
#: A 5 cm door sill (5 cm deep, the Bump default) lying across the floor at x = 3 m.
SILL = {"x_m": 3.0, "height_m": 0.05}


def drive_ahead(variant, steps=80):
    """Full joystick ahead until the episode ends; the env and its last step's result."""
    env = gym.make(ENV_ID, goal=(8.0, 0.0), variant=variant)
    _, info = env.reset(seed=0)
    assert info["tipped"] is False
    for _ in range(steps):
        _, reward, terminated, truncated, info = env.step(FULL_AHEAD)
        if terminated or truncated:
            break
    return env, reward, terminated, truncated, info


def lean_deg(env) -> float:
    """Angle between the chassis' up axis and the vertical (against gravity) [deg]."""
    twin = env.unwrapped.twin
    up = twin.data.xmat[twin.model.body("chassis").id].reshape(3, 3)[:, 2]
    g = twin.model.opt.gravity
    return math.degrees(math.acos(float(-up @ g) / float(np.linalg.norm(g))))


def test_hitting_a_sill_at_the_foot_of_a_ramp_tips_the_chair_and_terminates():
    env, reward, terminated, truncated, info = drive_ahead({"slope_rad": DOWNHILL, "bumps": [SILL]})
    assert terminated and not truncated
    assert info["tipped"] is True and not info["is_success"]
    assert info["reward_tip"] == -10.0 and reward < -9.0  # the default tip weight
    # Where: the casters (0.075 m radius) touch the sill's near edge (3.0 - 0.025 m, 0.05 m
    # high) with their centre sqrt(0.075^2 - 0.025^2) = 0.071 m before it; their contact
    # point is 0.40 m ahead of the axle (0.45 m swivel minus 0.05 m trail). So the chair
    # meets the sill with base_link at 2.975 - 0.071 - 0.40 = 2.50 m, and pitches over there.
    assert 2.35 <= info["true_x"] <= 2.6
    assert lean_deg(env) > 30.0
    # Not a borderline lean: carried on, the chair falls on its front (more than 90 degrees).
    base = env.unwrapped
    for _ in range(10):
        base.step(FULL_AHEAD)
    assert lean_deg(env) > 90.0


@pytest.mark.parametrize(
    "variant",
    [{"slope_rad": DOWNHILL}, {"bumps": [SILL]}],
    ids=["ramp-without-sill", "sill-on-flat-floor"],
)
def test_the_ramp_or_the_sill_alone_does_not_tip_the_chair(variant):
    # Each alone is driven safely to the goal 8 m ahead: the tip above needs both (the
    # controller holds 1.2 m/s down the ramp, and on the flat the sill is climbed).
    _, _, terminated, truncated, info = drive_ahead(variant)
    assert terminated and not truncated
    assert info["tipped"] is False
    assert info["true_x"] > 7.0
