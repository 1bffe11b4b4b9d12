"""The virtual chair: encoder samples written as the ESP32's real frame bytes into a pty.

:class:`VirtualDevice` turns :class:`~odometry.samples.EncoderSample` records into wire bytes
the way the firmware does (HELLO at boot and every second, wrapping counters, a sequence number,
a first-after-boot flag). :class:`VirtualChair` streams them into a pseudo-terminal, in real time
or as fast as the reader takes them, and injects faults on command or on a schedule: garbage
bytes, dropped frames, a reboot (new boot id, counts and clock restart) and an unplug (the pty
is closed, the device keeps running, a new pty appears behind the same ``link`` path). Any
iterable of samples drives it; :mod:`wheelchair_sim.commands.virtual_chair` feeds it a scenario.
"""

from __future__ import annotations

import fcntl
import os
import random
import select
import sys
import termios
import threading
import time
import tty
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from hardware import protocol as proto
from odometry.samples import EncoderSample

#: Fault kinds: ``garbage`` (arg: byte count), ``drop`` (arg: frame count), ``reboot`` (arg:
#: seconds the device is down), ``unplug`` (arg: seconds the cable stays out).
FAULT_KINDS = ("garbage", "drop", "reboot", "unplug")


@dataclass(frozen=True)
class Fault:
    """A fault to inject once device time reaches ``t`` [s] (sample time of the source)."""

    t: float
    kind: str
    arg: float = 0.0


class VirtualDevice:
    """The firmware's framing logic in Python: samples in, wire bytes out (no I/O).

    Args:
        sample_period_us: The period announced in HELLO [us].
        t0_us: Device clock at source time 0 [us]; set near 2**32 to exercise the wrap.
        count_offset: Added to both counts [counts]; set near 2**31 to exercise the wrap.
        seq0: First sequence number; set near 2**16 to exercise the wrap.
        seed: Seeds the boot ids.
    """

    def __init__(
        self,
        sample_period_us: int = 5000,
        *,
        t0_us: int = 0,
        count_offset: int = 0,
        seq0: int = 0,
        seed: int = 0,
    ) -> None:
        self._rng = random.Random(seed)
        self.sample_period_us = sample_period_us
        self.seq = seq0
        self._t_base = -t0_us / 1e6  # source time at which the device clock read 0 [s]
        self._base: tuple[int, int] | None = None
        self._offset = count_offset
        self._first = True
        self._last_hello_us: int | None = None
        self.boot_id = self._rng.getrandbits(32)
        self.reset_reason = 1  # ESP_RST_POWERON

    def reboot(self, t_boot: float) -> None:
        """Restart at source time ``t_boot`` [s]: clock, counts and sequence start from zero."""
        self.boot_id = self._rng.getrandbits(32)
        self.reset_reason = 3  # ESP_RST_SW
        self.seq = 0
        self._t_base = t_boot
        self._base = None
        self._offset = 0
        self._first = True
        self._last_hello_us = None

    def device_time_us(self, t: float) -> int:
        """Device clock [us] (unwrapped) at source time ``t`` [s]."""
        return round((t - self._t_base) * 1e6)

    def hello(self, t_us: int) -> proto.HelloFrame:
        """The HELLO frame the device would send now."""
        return proto.HelloFrame(
            self.seq,
            t_us,
            self.boot_id,
            self.reset_reason,
            (1, 0, 0),
            2400,
            100,
            20,
            self.sample_period_us,
        )

    def frames(self, sample: EncoderSample, extra_flags: int = 0) -> list[bytes]:
        """The frames for one sample: a HELLO when one is due, then the SAMPLE."""
        t_us = self.device_time_us(sample.t)
        if self._base is None:
            self._base = (sample.left_ticks, sample.right_ticks)
        out = []
        if self._last_hello_us is None or t_us - self._last_hello_us >= 1_000_000:
            out.append(proto.encode_hello(self.hello(t_us)))
            self._last_hello_us = t_us
            self.seq += 1
        flags = extra_flags | (proto.FLAG_FIRST_AFTER_BOOT if self._first else 0)
        left = sample.left_ticks - self._base[0] + self._offset
        right = sample.right_ticks - self._base[1] + self._offset
        out.append(proto.encode_sample(self.seq, t_us, left, right, flags))
        self.seq += 1
        self._first = False
        return out


class VirtualChair:
    """Streams samples as wire bytes into a pseudo-terminal, with fault injection.

    Args:
        samples: Any iterable of samples (the twin, a scenario, a list).
        realtime: Pace frames by sample time; otherwise write as fast as the reader reads.
        speed: Real-time factor when ``realtime`` (2.0 = twice as fast).
        link: Path of a symlink kept pointing at the current pty (survives unplugs).
        faults: Faults to inject at given sample times.
        device: The framing logic (defaults to a fresh :class:`VirtualDevice`).
    """

    def __init__(
        self,
        samples: Iterable[EncoderSample],
        *,
        realtime: bool = True,
        speed: float = 1.0,
        link: str | Path | None = None,
        faults: Iterable[Fault] = (),
        device: VirtualDevice | None = None,
    ) -> None:
        self._samples = samples
        self.realtime = realtime
        self.speed = speed
        self.link = Path(link) if link is not None else None
        self.device = device or VirtualDevice()
        self._faults = sorted(faults, key=lambda f: f.t)
        self._commands: list[Fault] = []
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self.done = threading.Event()
        self._thread: threading.Thread | None = None
        self._rng = random.Random(1)
        self.stats = dict.fromkeys(
            (
                "samples",
                "frames",
                "bytes",
                "garbage_bytes",
                "dropped_fault",
                "dropped_full",
                "reboots",
                "unplugs",
                "unread",
            ),
            0,
        )
        #: The last sample whose SAMPLE frame went into the pty.
        self.last_delivered: EncoderSample | None = None
        self._master = -1
        self._poll = select.poll()
        self.port = ""
        self._plug()

    # -- the pseudo-terminal --

    def _plug(self) -> None:
        master, slave = os.openpty()
        tty.setraw(slave)  # before any write, or the cooked tty echoes bytes back
        self.port = os.ttyname(slave)
        # Our own slave fd is closed, so the master polls POLLHUP exactly while no reader has
        # the port open: that is how "as fast as the reader takes them" waits for a reader.
        os.close(slave)
        os.set_blocking(master, False)
        self._master = master
        self._poll = select.poll()
        self._poll.register(master, select.POLLOUT | select.POLLHUP)
        if self.link is not None:
            tmp = self.link.with_name(self.link.name + ".tmp")
            tmp.unlink(missing_ok=True)
            tmp.symlink_to(self.port)
            tmp.replace(self.link)

    def _unplug(self) -> None:
        if self.link is not None:
            self.link.unlink(missing_ok=True)
        if self._master >= 0:
            os.close(self._master)
        self._master = -1

    @property
    def reader_attached(self) -> bool:
        """True while some process has the pty open."""
        if self._master < 0:
            return False
        return not any(ev & select.POLLHUP for _, ev in self._poll.poll(0))

    def unread_bytes(self) -> int:
        """Bytes written into the pty that the reader has not read yet."""
        if self._master < 0:
            return 0
        try:
            fd = os.open(self.port, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        except OSError:
            return 0
        try:
            buf = fcntl.ioctl(fd, termios.FIONREAD, b"\0\0\0\0")
        finally:
            os.close(fd)
        return int.from_bytes(buf, sys.byteorder)

    def _drain(self, timeout_s: float = 2.0, quiet_s: float = 0.05) -> None:
        """Fast mode: let the reader catch up, so an unplug cuts the line, not a backlog.

        The count of unread bytes misses bytes the kernel has not yet moved from the pty's
        flip buffer to the reader's queue, so it must stay at zero for ``quiet_s`` [s].
        """
        deadline = time.monotonic() + timeout_s
        quiet_since = time.monotonic()
        while time.monotonic() < deadline and not self._stop.is_set():
            if self.unread_bytes():
                quiet_since = time.monotonic()
            elif time.monotonic() - quiet_since >= quiet_s:
                return
            time.sleep(0.005)

    def close(self) -> None:
        """Stop streaming and remove the pty (and the link)."""
        self.stop()
        self._unplug()

    def _wait_writable(self) -> bool:
        """Fast mode: wait for a reader with room in the pty; False if stopped first."""
        while not self._stop.is_set():
            events = self._poll.poll(100)
            if events and not any(ev & select.POLLHUP for _, ev in events):
                return True
        return False

    def _write(self, data: bytes) -> bool:
        """Write all of ``data``; in real time give up (False) when the pty is full.

        With no reader attached, real time sends into the void (counted, not an error) and
        fast mode waits for one.
        """
        if not self.reader_attached:
            if self.realtime:
                self.stats["unread"] += 1
                return True
            if not self._wait_writable():
                return False
            # Give the reader's open() time to finish: pyserial flushes its input at the end.
            self._stop.wait(0.05)
        view = memoryview(data)
        while view:
            try:
                view = view[os.write(self._master, view) :]
            except BlockingIOError:
                if self.realtime or not self._wait_writable():
                    return False
        self.stats["bytes"] += len(data)
        return True

    # -- faults --

    def command(self, kind: str, arg: float = 0.0) -> None:
        """Inject a fault at the next sample (thread-safe); see :data:`FAULT_KINDS`."""
        if kind not in FAULT_KINDS:
            raise ValueError(f"unknown fault {kind!r}; choose from {', '.join(FAULT_KINDS)}")
        with self._lock:
            self._commands.append(Fault(0.0, kind, arg))

    def _due_faults(self, t: float) -> list[Fault]:
        due = []
        while self._faults and self._faults[0].t <= t:
            due.append(self._faults.pop(0))
        with self._lock:
            due += self._commands
            self._commands = []
        return due

    # -- streaming --

    def run(self) -> None:
        """Stream every sample in the calling thread (see :meth:`start` for a thread)."""
        drop = 0
        down_until = -float("inf")  # source time until which the device is off (rebooting)
        unplugged_until = -float("inf")
        pending_flags = 0
        t_first = wall_first = None
        try:
            for sample in self._samples:
                if self._stop.is_set():
                    break
                if t_first is None:
                    t_first, wall_first = sample.t, time.monotonic()
                if self.realtime:
                    delay = wall_first + (sample.t - t_first) / self.speed - time.monotonic()
                    if delay > 0 and self._stop.wait(delay):
                        break
                for fault in self._due_faults(sample.t):
                    if fault.kind == "garbage":
                        junk = self._rng.randbytes(int(fault.arg))
                        if self._master >= 0 and self._write(junk):
                            self.stats["garbage_bytes"] += len(junk)
                    elif fault.kind == "drop":
                        drop += int(fault.arg)
                    elif fault.kind == "reboot":
                        down_until = sample.t + fault.arg
                        self.stats["reboots"] += 1
                    else:
                        unplugged_until = sample.t + fault.arg
                        self.stats["unplugs"] += 1
                        if not self.realtime:
                            self._drain()
                        self._unplug()
                if down_until > -float("inf"):
                    if sample.t < down_until:
                        continue  # powered off: counts during the boot are lost, as on the chair
                    self.device.reboot(sample.t)
                    down_until = -float("inf")
                if self._master < 0 and sample.t >= unplugged_until:
                    self._plug()
                frames = self.device.frames(sample, pending_flags)
                pending_flags = 0
                self.stats["samples"] += 1
                for frame in frames:
                    if drop and frame is frames[-1]:
                        drop -= 1
                        self.stats["dropped_fault"] += 1
                    elif self._master < 0:
                        pass  # unplugged: the bytes go nowhere
                    elif self._write(frame):
                        self.stats["frames"] += 1
                        if frame is frames[-1]:
                            self.last_delivered = sample
                    else:
                        self.stats["dropped_full"] += 1
                        pending_flags = proto.FLAG_FRAMES_DROPPED
        finally:
            self.done.set()

    def start(self) -> VirtualChair:
        """Stream on a background thread."""
        self._thread = threading.Thread(target=self.run, name="virtual-chair", daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout: float = 2.0) -> None:
        """Stop streaming (the pty stays open until :meth:`close`)."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def __enter__(self) -> VirtualChair:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
