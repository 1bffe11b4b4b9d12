from pathlib import Path

import pytest

from odometry.errors import ConfigError
from wheelchair_sim import paths


def test_data_folders_are_found_in_the_checkout():
    root = Path(__file__).resolve().parent.parent
    assert paths.models_dir() == root / "models"
    assert paths.scenarios_dir() == root / "scenarios"


def test_missing_data_folder_names_the_path_and_the_fix(tmp_path, monkeypatch):
    monkeypatch.setenv(paths.HOME_ENV, str(tmp_path))
    with pytest.raises(ConfigError, match=r"models not found.*pip install -e"):
        paths.models_dir()
