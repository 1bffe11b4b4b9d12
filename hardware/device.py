"""The firmware's framing logic in Python, for the virtual chair and tests.

Mirrors ``firmware/core/wc_sampler.c``: a HELLO at boot and every second of device time,
then each SAMPLE with a frame-wide sequence number, wrapping counters and clock, and the
first-after-boot flag; a reboot restarts counts, clock and sequence under a new boot id.
"""

from __future__ import annotations

import random

from hardware import protocol as proto
from odometry.samples import EncoderSample

__all__ = ["VirtualDevice"]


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
