"""RerunEpisodeRecorder: each episode becomes one .rrd holding what the env returned."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
pytest.importorskip("rerun")
pytest.importorskip("mujoco")
from rerun.chunk import RrdReader  # noqa: E402

from wheelchair_sim.envs import ENV_ID, RerunEpisodeRecorder, register_envs  # noqa: E402

register_envs()


def scalars(path, entity):
    values = []
    for chunk in RrdReader(path).stream().filter(content=entity, is_static=False):
        if chunk.entity_path == "/" + entity:
            batch = chunk.to_record_batch()
            ns = batch.column("time").cast("int64").to_pylist()
            scalar_rows = [v[0] for v in batch.column("Scalars:scalars").to_pylist()]
            values += zip(ns, scalar_rows, strict=True)
    values.sort()
    return np.array([v[0] for v in values]) / 1e9, np.array([v[1] for v in values])


def test_each_episode_is_written_with_its_rewards_and_joystick(tmp_path):
    env = RerunEpisodeRecorder(gym.make(ENV_ID, time_limit_s=0.6), tmp_path, name_prefix="ep")
    returns = []
    actions = np.array([[1.0, 0.5], [2.0, -3.0]], dtype=np.float32)  # the second one is clipped
    for episode in range(2):
        env.reset(seed=episode)
        total, done = 0.0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(actions[episode])
            total += reward
            done = terminated or truncated
        returns.append(total)
    env.close()
    assert [p.name for p in env.paths] == ["ep-0000.rrd", "ep-0001.rrd"]
    for path, total, action in zip(env.paths, returns, actions, strict=True):
        t, rewards = scalars(path, "env/reward")
        # 0.6 s of 0.1 s steps: six rewards at 0.1 ... 0.6 s, summing to the episode's return.
        np.testing.assert_allclose(t, np.arange(1, 7) * 0.1, atol=1e-9)
        assert rewards.sum() == pytest.approx(total)
        _, turn = scalars(path, "env/action/turn")
        np.testing.assert_allclose(turn, np.clip(action[1], -1, 1))
        _, forward = scalars(path, "env/action/forward")
        np.testing.assert_allclose(forward, np.clip(action[0], -1, 1))


def test_the_recording_holds_the_route_and_its_own_layout(tmp_path):
    env = RerunEpisodeRecorder(gym.make(ENV_ID, time_limit_s=0.2), tmp_path)
    env.reset(seed=0)
    waypoints = np.array(env.unwrapped.waypoints, dtype=float)
    env.step(np.array([1.0, 0.0], dtype=np.float32))
    env.close()
    (path,) = env.paths
    reader = RrdReader(path)
    assert len(reader.blueprints()) == 1
    (chunk,) = [
        c
        for c in reader.stream().filter(content="world/waypoints", is_static=True)
        if c.entity_path == "/world/waypoints"
    ]
    xyz = np.array(chunk.to_record_batch().to_pydict()["Points3D:positions"][0])
    # The route's (x, y) as given to the env, drawn just above the floor; float32 storage.
    np.testing.assert_allclose(xyz[:, :2], waypoints, atol=1e-6)


def test_an_episode_cut_short_by_reset_is_still_written(tmp_path):
    env = RerunEpisodeRecorder(gym.make(ENV_ID), tmp_path)
    env.reset(seed=0)
    env.step(np.array([1.0, 0.0], dtype=np.float32))
    env.reset(seed=1)
    assert len(env.paths) == 1 and env.paths[0].exists()
    env.close()
    assert len(env.paths) == 2


def test_rerun_off_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv("RERUN", "off")
    env = RerunEpisodeRecorder(gym.make(ENV_ID, time_limit_s=0.2), tmp_path)
    env.reset(seed=0)
    env.step(np.array([1.0, 0.0], dtype=np.float32))
    env.step(np.array([1.0, 0.0], dtype=np.float32))
    env.close()
    assert env.paths == [] and list(tmp_path.iterdir()) == []
