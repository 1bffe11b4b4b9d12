"""The benchmark command runs and prints its table (figures are not asserted)."""

from odometry import bench
from wheelchair_sim.cli import main


def test_python_module_bench_prints_every_profile(capsys):
    assert bench.main(["--samples", "3000", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    for label in ("paper", "default", "default, every sample", "streaming/s", "batch/s"):
        assert label in out


def test_wheelchair_sim_bench_odometry(capsys):
    assert (
        main(["bench", "odometry", "--samples", "2000", "--profiles", "paper", "--repeats", "1"])
        == 0
    )
    out = capsys.readouterr().out
    assert "2,000 samples" in out and "paper" in out
