"""WheelchairNav-v0 keeps Gymnasium's contract: types, seeding across episodes, its docstring."""

import ast
import inspect
import re

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
pytest.importorskip("mujoco")

from wheelchair_sim.envs import ENV_ID, WheelchairNavEnv, register_envs  # noqa: E402

register_envs()
ACTIONS = np.random.default_rng(3).uniform(-1, 1, size=(40, 2)).astype(np.float32)


def rollout(env, seed, options=None):
    """Observations and rewards of one episode of ACTIONS after ``reset(seed=seed)``."""
    obs, _ = env.reset(seed=seed, options=options)
    trace, rewards = [obs], []
    for a in ACTIONS:
        obs, reward, *_ = env.step(a)
        trace.append(obs)
        rewards.append(reward)
    return np.array(trace), np.array(rewards)


def test_flags_are_python_bools_and_the_reward_a_python_float():
    env = gym.make(ENV_ID, goal=(3.0, 0.0))
    _, info_reset = env.reset(seed=0)
    _, reward, terminated, truncated, info = env.step(ACTIONS[0])
    assert type(reward) is float
    assert type(terminated) is bool and type(truncated) is bool
    for flags in (info_reset, info):
        assert type(flags["is_success"]) is bool and type(flags["tipped"]) is bool
    # Reset and step report the same keys with the same types (vector envs stack them).
    assert {k: type(v) for k, v in info_reset.items()} == {k: type(v) for k, v in info.items()}


@pytest.mark.parametrize("preset", ["realistic", "paper-chair"])
def test_one_env_replays_a_seed_across_episodes(preset):
    # The env keeps its twin across resets and reseeds the encoders: an episode with seed 7
    # after episodes with other seeds (and one on another floor, which rebuilds the twin)
    # must equal the first seed-7 episode and that of a freshly made env, bit for bit.
    env = gym.make(ENV_ID, encoder_errors=preset, goal=(3.0, 0.0))
    first = rollout(env, 7)
    other = rollout(env, 8)
    rollout(env, 9, options={"floor": "vinyl"})
    again = rollout(env, 7)
    fresh = rollout(gym.make(ENV_ID, encoder_errors=preset, goal=(3.0, 0.0)), 7)
    for trace in (again, fresh):
        np.testing.assert_array_equal(trace[0], first[0])
        np.testing.assert_array_equal(trace[1], first[1])
    # The goal is fixed, so only the encoders' random errors can tell the seeds apart: the
    # seed reaches them (the first observation, before any motion, is the same).
    np.testing.assert_array_equal(other[0][0], first[0][0])
    assert not np.array_equal(other[0], first[0])


SECTIONS = (
    "Description",
    "Action Space",
    "Observation Space",
    "Rewards",
    "Starting State",
    "Episode End",
    "Arguments",
    "Version History",
)


def test_docstring_has_gymnasiums_sections_in_order():
    doc = inspect.getdoc(WheelchairNavEnv)
    headings = re.findall(r"^## (.+)$", doc, flags=re.MULTILINE)
    assert tuple(headings) == SECTIONS
    # The tables give units: a Unit column for observations, [m/s] and rad/s for actions.
    assert "| Unit" in doc and "[m/s]" in doc and "rad/s" in doc


def test_docstring_lists_every_constructor_keyword_with_its_default():
    doc = inspect.getdoc(WheelchairNavEnv)
    arguments = doc.split("## Arguments", 1)[1].split("## Version History", 1)[0]
    rows = re.findall(r"^\| `(\w+)`\s*\|\s*(.+?)\s*\|", arguments, flags=re.MULTILINE)
    documented = {name: ast.literal_eval(default.strip("`")) for name, default in rows}
    params = inspect.signature(WheelchairNavEnv.__init__).parameters
    actual = {name: p.default for name, p in params.items() if name != "self"}
    assert documented == actual
