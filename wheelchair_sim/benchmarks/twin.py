"""``wheelchair-sim bench twin``: the twin's throughput beside bare ``mj_step`` physics.

One run times, on the same model and the same simulated duration of driving: the full twin
(controller, brake logic, encoders, chunked physics) with ideal and with realistic encoders, and
two bare loops of the same physics (``mj_step`` once per control period with ``nstep``, and
once per physics step). The overhead is the twin's wall time over the bare ``nstep`` loop's.
"""

from __future__ import annotations

import argparse
import time

NAME = "twin"
HELP = "Twin throughput (simulated s per wall s) beside a bare mj_step loop, and the overhead."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options: simulated duration and repeats."""
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run")
    parser.add_argument("--repeats", type=int, default=3, help="runs per case; best is kept")


_CYCLE = ((1.0, 0.0), (0.8, 0.5), (0.0, 1.2), (-0.4, 0.0), (0.0, 0.0))


def _drive(twin, seconds: float, record: list | None = None) -> float:
    """Wall time [s] of the twin driving a fixed command cycle for a duration [s].

    A new twist every 2 s: straight, curve, turn in place, reverse, stop (brakes on). With
    ``record``, the motor inputs and brake states of each period are appended to it.
    """
    steps = round(seconds / twin.control_dt)
    data = twin.data
    start = time.perf_counter()
    for i in range(steps):
        if i % 100 == 0:
            twin.command_twist(*_CYCLE[(i // 100) % len(_CYCLE)])
        twin.step()
        if record is not None:
            record.append((data.ctrl.copy(), data.eq_active.copy(), twin.model.eq_data.copy()))
    return time.perf_counter() - start


def _bare(twin, record: list, nstep: int) -> float:
    """Wall time [s] of mj_step alone replaying the twin's recorded inputs from the same start.

    The physics is the twin's, step for step; only the controller, brake logic and encoders
    are missing (the brake switches are applied where the twin applied them, outside the
    clock, because a bare loop of this chair would need them too).
    """
    import mujoco

    twin.reset()
    model, data = twin.model, twin.data
    per_control = round(twin.control_dt / model.opt.timestep)
    wall = 0.0
    for ctrl, eq_active, eq_data in record:
        if (eq_active != data.eq_active).any():
            data.eq_active[:] = eq_active
            model.eq_data[:] = eq_data
        data.ctrl[:] = ctrl
        start = time.perf_counter()
        for _ in range(per_control // nstep):
            mujoco.mj_step(model, data, nstep=nstep)
        wall += time.perf_counter() - start
    return wall


def run(args: argparse.Namespace) -> int:
    """Time every case, print simulated seconds per wall second and the overhead."""
    from wheelchair_sim.encoders import ENCODER_PRESETS
    from wheelchair_sim.twin import ChairTwin

    seconds = float(args.seconds)
    twins = {
        "twin, ideal encoders": ChairTwin(),
        "twin, realistic encoders": ChairTwin(encoder_errors=ENCODER_PRESETS["realistic"]),
    }
    record: list = []
    reference = twins["twin, ideal encoders"]
    _drive(reference, seconds, record)
    walls: dict[str, float] = {}
    bare = {"bare mj_step, nstep per control period": 10, "bare mj_step, nstep=1 loop": 1}
    for _ in range(max(1, args.repeats)):
        for name, twin in twins.items():
            twin.reset()
            walls[name] = min(walls.get(name, float("inf")), _drive(twin, seconds))
        for name, nstep in bare.items():
            walls[name] = min(walls.get(name, float("inf")), _bare(reference, record, nstep))
    base = walls["bare mj_step, nstep per control period"]
    print(
        f"simulated {seconds:g} s per run, best of {args.repeats}; physics step 2 ms, "
        "control period 20 ms, encoders latch every 10 ms"
    )
    print(f"{'case':42s} {'sim s / wall s':>15s} {'us / physics step':>18s} {'overhead':>9s}")
    steps = seconds / reference.model.opt.timestep
    for name, wall in walls.items():
        print(
            f"{name:42s} {seconds / wall:15.1f} {wall / steps * 1e6:18.2f} "
            f"{(wall / base - 1) * 100:8.1f}%"
        )
    return 0
