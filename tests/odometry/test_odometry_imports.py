"""The odometry core runs on the chair's computer with numpy alone."""

import pkgutil
import subprocess
import sys

import odometry

HEAVY = ("mujoco", "gymnasium", "rerun", "serial", "matplotlib", "tomli_w", "hardware")


def loaded_after(modules, preload=""):
    """Heavy modules in sys.modules of a fresh interpreter after importing ``modules``."""
    code = (
        "import importlib, sys\n"
        f"{preload}\n"
        "import odometry\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        "assert 'numpy' in sys.modules\n"  # the probe sees what the package did load
        f"print(','.join(m for m in {HEAVY!r} if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return out.stdout.strip()


def test_odometry_and_every_submodule_import_nothing_heavy():
    modules = sorted(f"odometry.{m.name}" for m in pkgutil.iter_modules(odometry.__path__))
    assert "odometry.estimator" in modules and "odometry.bench" in modules
    assert loaded_after(modules) == ""


def test_the_probe_would_see_a_heavy_import():
    # The same probe reports a module that something did import: the test above can fail.
    assert loaded_after(["odometry.samples"], preload="import serial") == "serial"


def test_shipped_profiles_and_tables_are_package_data():
    from importlib import resources

    root = resources.files("odometry")
    for name in ("profiles/paper.toml", "profiles/default.toml", "data/table1_tachometer_rpm.csv"):
        assert root.joinpath(name).is_file()
