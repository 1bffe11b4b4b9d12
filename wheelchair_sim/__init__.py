"""The MuJoCo digital twin of the paper's wheelchair, its scenarios, CLI and sinks."""

# Registers WheelchairNav-v0 when gymnasium is already loaded, so that
# gymnasium.make("wheelchair_sim:WheelchairNav-v0") works; imports neither gymnasium nor mujoco.
import wheelchair_sim.envs  # noqa: F401

__version__ = "0.1.0"
