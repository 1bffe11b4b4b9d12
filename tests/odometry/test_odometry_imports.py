"""The odometry core runs on the chair's computer with numpy alone."""

import pkgutil
import subprocess
import sys

import odometry

HEAVY = ("mujoco", "gymnasium", "rerun", "serial", "matplotlib", "tomli_w", "hardware")


def test_odometry_and_every_submodule_import_nothing_heavy():
    modules = sorted(f"odometry.{m.name}" for m in pkgutil.iter_modules(odometry.__path__))
    assert "odometry.estimator" in modules and "odometry.bench" in modules
    code = (
        "import importlib, sys\n"
        "import odometry\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        f"print(','.join(m for m in {HEAVY!r} if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_shipped_profiles_and_tables_are_package_data():
    from importlib import resources

    root = resources.files("odometry")
    for name in ("profiles/paper.toml", "profiles/default.toml", "data/table1_tachometer_rpm.csv"):
        assert root.joinpath(name).is_file()
