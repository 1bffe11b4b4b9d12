"""Where the project's data folders (models, scenarios) live."""

from __future__ import annotations

import os
from pathlib import Path

from odometry.errors import ConfigError

#: Environment variable naming a checkout whose ``models/`` and ``scenarios/`` to use.
HOME_ENV = "WHEELCHAIR_SIM_HOME"


def project_root() -> Path:
    """The folder holding ``models/`` and ``scenarios/``.

    Returns:
        ``$WHEELCHAIR_SIM_HOME`` if set, else the checkout this package was installed from
        (the README installs it editable, ``pip install -e``).
    """
    env = os.environ.get(HOME_ENV)
    return Path(env) if env else Path(__file__).resolve().parent.parent


def _data_dir(name: str) -> Path:
    path = project_root() / name
    if not path.is_dir():
        raise ConfigError(
            f"data folder {path} not found: install from a clone with `pip install -e .` "
            f"or set {HOME_ENV} to the clone"
        )
    return path


def models_dir() -> Path:
    """The ``models/`` folder (MJCF files of the chair and its scenes)."""
    return _data_dir("models")


def scenarios_dir() -> Path:
    """The ``scenarios/`` folder (one TOML file per experiment)."""
    return _data_dir("scenarios")
