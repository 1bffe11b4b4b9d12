"""The example in wheelchair_sim/envs/README.md runs and does what the text says."""

import contextlib
import io
import re
from pathlib import Path

import pytest

pytest.importorskip("gymnasium")
pytest.importorskip("mujoco")

import wheelchair_sim.envs

README = Path(wheelchair_sim.envs.__file__).with_name("README.md")


def test_readme_example_runs_and_prints_what_the_text_says():
    text = README.read_text(encoding="utf-8")
    (code,) = re.findall(r"```python\n(.*?)```", text, flags=re.DOTALL)
    # gym.make("wheelchair_sim:...") finds the id once registered, however the package loaded.
    wheelchair_sim.envs.register_envs()
    namespace: dict = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(README), "exec"), namespace)
    # The text: the episode ends on odometry's arrival, short of the true goal.
    assert namespace["terminated"] and not namespace["info"]["is_success"]
    printed = out.getvalue().strip()
    assert f"This prints `{printed}`" in text
