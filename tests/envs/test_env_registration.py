"""Registration: cheap to import, never pulls gymnasium in, and makes gym.make("module:Id") work."""

import subprocess
import sys
import textwrap

import pytest

pytest.importorskip("gymnasium")


def run(code: str) -> str:
    out = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    return out.stdout.strip()


def test_importing_the_package_imports_neither_gymnasium_nor_mujoco():
    # The chair's computer has no gymnasium; the CLI must start fast.
    loaded = run(
        """
        import sys
        import wheelchair_sim.envs
        print(sorted(m for m in ("gymnasium", "mujoco") if m in sys.modules))
        """
    )
    assert loaded == "[]"


@pytest.mark.parametrize("module", ["wheelchair_sim", "wheelchair_sim.envs"])
def test_gym_make_with_the_module_prefix_registers_and_builds_the_env(module):
    # gym.make imports the module after gymnasium; importing wheelchair_sim imports
    # wheelchair_sim.envs, whose import registers the id because gymnasium is loaded.
    shape = run(
        f"""
        import gymnasium as gym
        env = gym.make("{module}:WheelchairNav-v0")
        obs, info = env.reset(seed=0)
        print(obs.shape, env.spec.id)
        """
    )
    assert shape == "(10,) WheelchairNav-v0"


def test_register_envs_is_idempotent_and_reports_success():
    from gymnasium.envs.registration import registry

    from wheelchair_sim.envs import ENV_ID, register_envs

    assert register_envs() is True
    assert register_envs() is True
    assert ENV_ID in registry
