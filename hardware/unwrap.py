"""From wrapping device frames to :class:`~odometry.samples.EncoderSample`: unwrap and epochs.

The device sends 32-bit counts, a 32-bit microsecond clock and a 16-bit sequence number, all
wrapping. The host takes modular differences between consecutive frames and accumulates them
into unbounded ints, so a lost frame loses no distance (the counts are cumulative). An epoch
starts whenever continuity with the previous sample cannot be proven:

- a HELLO with a boot id other than the current one (the device rebooted);
- a SAMPLE flagged first-after-boot (its HELLO was lost);
- device time running backwards (a reboot whose HELLO and first sample were both lost);
- a gap longer than ``max_gap_s`` in device or host time: beyond about 35 min the 32-bit
  clock difference is ambiguous, so counts cannot be trusted to join up.

Device time, never host arrival time, gives ``t``; host time is used only for the gap check.
A sample the device flagged with a counter fault (a step no wheel can make, such as a reading
taken at the instant the PCNT counter wrapped) is dropped: the counts are cumulative, so the
next good sample carries all the travel and a one-sample spike never reaches the pose.
"""

from __future__ import annotations

from dataclasses import dataclass

from hardware.protocol import (
    FLAG_COUNTER_FAULT,
    FLAG_FIRST_AFTER_BOOT,
    FLAG_FRAMES_DROPPED,
    FLAG_SAMPLER_LATE,
    Frame,
    HelloFrame,
)
from odometry.errors import ConfigError
from odometry.samples import EncoderSample

_U16 = 0xFFFF
_U32 = 0xFFFFFFFF
_HALF_U32 = 0x80000000
#: Longest gap [s] across which counts and time are joined up (the 32-bit microsecond
#: clock's half range is 2147 s, so anything below it is unambiguous).
DEFAULT_MAX_GAP_S = 1800.0
#: ``max_gap_s`` must stay below this [s]: half the 32-bit microsecond clock's range.
MAX_GAP_LIMIT_S = _HALF_U32 / 1e6


def wrap_diff(new: int, old: int, bits: int) -> int:
    """Signed modular difference ``new - old`` of two ``bits``-wide counters.

    Returns:
        The difference in ``[-2**(bits-1), 2**(bits-1))``.
    """
    half = 1 << (bits - 1)
    return ((new - old + half) & ((1 << bits) - 1)) - half


@dataclass
class LinkStats:
    """What happened on the link; every field is a count since the start.

    Attributes:
        samples: SAMPLE frames turned into samples.
        hellos: HELLO frames received.
        lost_frames: Frames missing according to the sequence numbers.
        duplicates: Frames received twice (same sequence number), dropped.
        stale: Samples whose device time did not advance, dropped.
        reboots: Device reboots seen (new boot id or first-after-boot flag).
        discontinuities: Epochs started because time ran backwards or a gap was too long.
        device_dropped: Samples the device flagged as following frames it could not queue.
        sampler_late: Samples the device flagged as latched late.
        counter_faults: Samples the device flagged with a counter fault, dropped.
    """

    samples: int = 0
    hellos: int = 0
    lost_frames: int = 0
    duplicates: int = 0
    stale: int = 0
    reboots: int = 0
    discontinuities: int = 0
    device_dropped: int = 0
    sampler_late: int = 0
    counter_faults: int = 0


class SampleUnwrapper:
    """Turns decoded frames into :class:`EncoderSample` with unbounded counts and epochs.

    Args:
        max_gap_s: Longest gap [s] in device or host time across which an epoch continues.
    """

    def __init__(self, max_gap_s: float = DEFAULT_MAX_GAP_S) -> None:
        if not 0 < max_gap_s < MAX_GAP_LIMIT_S:
            raise ConfigError(f"max_gap_s must be in (0, 2147) s, got {max_gap_s!r}")
        self._max_gap_us = int(max_gap_s * 1e6)
        self._max_gap_s = max_gap_s
        self.stats = LinkStats()
        self.epoch = 0
        self.boot_id: int | None = None
        self.hello: HelloFrame | None = None
        self._epoch_samples = 0
        self._last_seq: int | None = None
        self._last_host: float | None = None
        self._raw = (0, 0, 0)  # last (t_us, left, right) as sent
        self._acc = (0, 0, 0)  # the same, unwrapped

    def _new_epoch(self) -> None:
        if self._epoch_samples:
            self.epoch += 1
        self._epoch_samples = 0

    def _check_seq(self, seq: int) -> bool:
        """Count lost frames; False for a duplicate."""
        if self._last_seq is not None:
            d = (seq - self._last_seq) & _U16
            if d == 0:
                self.stats.duplicates += 1
                return False
            self.stats.lost_frames += d - 1
        self._last_seq = seq
        return True

    def push(self, frame: Frame, host_time: float | None = None) -> EncoderSample | None:
        """Take one decoded frame.

        Args:
            frame: A SAMPLE or HELLO frame.
            host_time: Host clock when the frame's bytes arrived [s] (any monotonic clock),
                used only to detect gaps too long to join up; None skips that check.

        Returns:
            The sample, or None for a HELLO, a duplicate, a stale or a counter-fault sample.
        """
        if frame.__class__ is HelloFrame:
            self.stats.hellos += 1
            if frame.boot_id != self.boot_id:
                if self.boot_id is not None:
                    self.stats.reboots += 1
                    self._new_epoch()
                    self._last_seq = None
                self.boot_id = frame.boot_id
            self.hello = frame
            self._check_seq(frame.seq)
            return None

        seq, t_us, left, right, flags = frame
        if flags & FLAG_FIRST_AFTER_BOOT and self._epoch_samples:
            self.stats.reboots += 1
            self._new_epoch()
            self.boot_id = None  # learnt from the next HELLO
            self._last_seq = None
        if not self._check_seq(seq):
            return None
        if flags:
            self._count_flags(flags)
            if flags & FLAG_COUNTER_FAULT and self._epoch_samples:
                return None
        if self._epoch_samples:
            t_raw, l_raw, r_raw = self._raw
            dt = (t_us - t_raw) & _U32
            host_gap = 0.0
            if host_time is not None and self._last_host is not None:
                host_gap = host_time - self._last_host
            if dt == 0:
                self.stats.stale += 1
                return None
            if dt >= _HALF_U32 or dt > self._max_gap_us or host_gap > self._max_gap_s:
                self.stats.discontinuities += 1
                self._new_epoch()
        self._last_host = host_time if host_time is not None else self._last_host
        if self._epoch_samples:
            t_acc, l_acc, r_acc = self._acc
            t_raw, l_raw, r_raw = self._raw
            acc = (
                t_acc + ((t_us - t_raw) & _U32),
                l_acc + (((left - l_raw + _HALF_U32) & _U32) - _HALF_U32),
                r_acc + (((right - r_raw + _HALF_U32) & _U32) - _HALF_U32),
            )
        else:
            acc = (t_us, left, right)
        self._acc = acc
        self._raw = (t_us, left, right)
        self._epoch_samples += 1
        self.stats.samples += 1
        return EncoderSample(acc[0] / 1e6, acc[1], acc[2], self.epoch)

    def _count_flags(self, flags: int) -> None:
        if flags & FLAG_FRAMES_DROPPED:
            self.stats.device_dropped += 1
        if flags & FLAG_SAMPLER_LATE:
            self.stats.sampler_late += 1
        if flags & FLAG_COUNTER_FAULT:
            self.stats.counter_faults += 1
