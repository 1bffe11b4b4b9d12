"""The live, replay and virtual-chair commands."""

import os
import signal
import subprocess
import sys
import threading
import time

from hardware.serial_source import SerialSource
from hardware.session import read_poses
from odometry.samples import EncoderSample
from wheelchair_sim.cli import main
from wheelchair_sim.virtual_chair import Fault, VirtualChair


def arc_samples(n=1200):
    return [EncoderSample(0.005 * k, 60 * k, 68 * k) for k in range(1, n + 1)]


def test_live_with_a_missing_port_is_one_clear_line(tmp_path, capsys):
    port, log = tmp_path / "ttyNOPE", tmp_path / "run.wcraw"
    assert main(["live", "--port", str(port), "--log", str(log)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"cannot open serial port {port}" in err
    assert not log.exists()  # nothing was recorded, so no empty log is left behind


def test_replay_of_a_missing_log_is_one_clear_line(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "nope.wcraw")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_replay_reproduces_a_live_run_exactly(tmp_path, capsys):
    link, log = tmp_path / "ttyVCHAIR0", tmp_path / "run.wcraw"
    faults = [
        Fault(0.5, "garbage", 300),
        Fault(1.0, "drop", 5),
        Fault(2.0, "unplug", 0.3),
        Fault(4.0, "reboot", 0.2),
    ]
    chair = VirtualChair(arc_samples(), realtime=False, link=link, faults=faults)
    timer = threading.Timer(0.3, chair.start)  # after `live` has opened the port
    timer.start()
    try:
        args = ["live", "--port", str(link), "--duration", "2.5", "--quiet"]
        assert main([*args, "--log", str(log), "--poses", str(tmp_path / "live.csv")]) == 0
    finally:
        timer.cancel()
        chair.close()
    live_out = capsys.readouterr().out
    assert "reconnects=1" in live_out and "reboots=1" in live_out
    assert main(["replay", str(log), "--poses", str(tmp_path / "replay.csv")]) == 0
    live, replay = read_poses(tmp_path / "live.csv"), read_poses(tmp_path / "replay.csv")
    # The run crossed an unplug and a reboot: two epochs, hundreds of updates.
    assert {r.epoch for r in live} == {0, 1} and len(live) > 200
    assert replay == live  # bit for bit, every field of every row
    # Another profile on the same log gives other poses: the profile is really applied.
    assert main(["replay", str(log), "--profile", "paper", "--poses", str(tmp_path / "p.csv")]) == 0
    assert read_poses(tmp_path / "p.csv")[-1] != live[-1]


LIVE_WITHOUT_SIM = """
import sys, threading
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("mujoco", "rerun", "gymnasium", "matplotlib"):
            raise ImportError(f"{name} is not installed on the chair computer")
sys.meta_path.insert(0, Block())
from odometry.samples import EncoderSample
from wheelchair_sim.cli import main
from wheelchair_sim.virtual_chair import VirtualChair
chair = VirtualChair([EncoderSample(0.005 * k, 60 * k, 68 * k) for k in range(1, 200)], speed=2)
threading.Timer(0.2, chair.start).start()
code = main(["live", "--port", chair.port, "--duration", "1.0", "--no-log", "--quiet"])
chair.close()
sys.exit(code)
"""


def test_live_needs_only_the_hardware_extra():
    out = subprocess.run(
        [sys.executable, "-c", LIVE_WITHOUT_SIM], capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 0, out.stderr
    assert "done: " in out.stdout and "pose updates" in out.stdout
    assert " 0 pose updates" not in out.stdout


def test_virtual_chair_command_serves_a_scenario_and_takes_fault_commands(tmp_path):
    link = tmp_path / "ttyVCHAIR0"
    cmd = [sys.executable, "-m", "wheelchair_sim", "virtual-chair", "turn-90", "--speed", "3"]
    proc = subprocess.Popen(
        [*cmd, "--link", str(link)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 30
        while not link.exists() and time.monotonic() < deadline:
            assert proc.poll() is None, proc.stderr.read()
            time.sleep(0.05)
        received = []
        with SerialSource(link) as source:
            while time.monotonic() < deadline and not any(s.epoch == 1 for s in received):
                s = source.get(timeout=0.1)
                if s is not None:
                    received.append(s)
                    if len(received) == 50:
                        proc.stdin.write("reboot 0.1\n")
                        proc.stdin.flush()
        assert len(received) > 50
        assert any(s.epoch == 1 for s in received)  # the typed reboot reached the host
    finally:
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=10)
    assert proc.returncode == 0, err
    assert f"wheelchair-sim live --port {link}" in out
    assert not os.path.lexists(link)  # Ctrl-C removed the port
