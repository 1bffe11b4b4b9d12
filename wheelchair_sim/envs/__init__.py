"""The Gymnasium environment: drive the chair seeing only its odometry.

``gymnasium.make("wheelchair_sim:WheelchairNav-v0")`` builds
:class:`~wheelchair_sim.envs.nav.WheelchairNavEnv`. Importing this package is cheap and never
imports gymnasium or mujoco: it registers the environment only when gymnasium is already
loaded (``gymnasium.make("module:Id")`` imports the module after gymnasium, so that is always
the case there). Call :func:`register_envs` to register explicitly.
"""

from __future__ import annotations

import sys
from typing import Any

#: The environment's Gymnasium id.
ENV_ID = "WheelchairNav-v0"
_ENTRY_POINT = "wheelchair_sim.envs.nav:WheelchairNavEnv"


def register_envs() -> bool:
    """Register ``WheelchairNav-v0`` with Gymnasium (idempotent).

    Returns:
        True if the environment is registered, False when gymnasium is not installed (the
        chair's computer needs only the odometry core).
    """
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:
        return False
    if ENV_ID not in registry:
        # Time limits are truncation inside the env (in simulated seconds), so no TimeLimit.
        register(id=ENV_ID, entry_point=_ENTRY_POINT, nondeterministic=False)
    return True


def register_if_gymnasium_loaded() -> None:
    """Register only if gymnasium is already imported; what package imports call."""
    if "gymnasium" in sys.modules:
        register_envs()


def __getattr__(name: str) -> Any:
    # The environment classes load gymnasium and mujoco: only on first use.
    if name == "WheelchairNavEnv":
        from wheelchair_sim.envs.nav import WheelchairNavEnv

        return WheelchairNavEnv
    if name == "RerunEpisodeRecorder":
        from wheelchair_sim.envs.recorder import RerunEpisodeRecorder

        return RerunEpisodeRecorder
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "ENV_ID",
    "RerunEpisodeRecorder",
    "WheelchairNavEnv",
    "register_envs",
    "register_if_gymnasium_loaded",
]

register_if_gymnasium_loaded()
