"""Raw stream logs: every byte received from the chair, with arrival times, and their replay.

File layout: the magic line ``WCRAWLOG1``, one JSON line of metadata, then records of
``<u8 kind, f64 host_time [s], u32 length>`` followed by ``length`` bytes. Kinds: DATA (bytes
as read from the port), OPEN (the port was (re)opened; payload is the port name) and CLOSE (the
port was lost or closed; payload is the reason). ``host_time`` is the host's monotonic clock.

The writer flushes and fsyncs at least every ``flush_interval`` seconds of the caller's clock,
so a crash or power cut loses at most that much. The reader stops cleanly at a truncated last
record. A file without the magic line is read as a bare byte dump (``cat /dev/ttyUSB0 > f``).
"""

from __future__ import annotations

import json
import os
import struct
import time
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

from hardware.link import LinkDecoder
from hardware.unwrap import DEFAULT_MAX_GAP_S
from odometry.errors import ConfigError
from odometry.samples import EncoderSample

MAGIC = b"WCRAWLOG1\n"
DATA, OPEN, CLOSE = 1, 2, 3
_REC = struct.Struct("<BdI")
_DUMP_CHUNK = 4096


class Record(NamedTuple):
    """One raw-log record.

    Attributes:
        kind: ``DATA``, ``OPEN`` or ``CLOSE``.
        host_time: Host monotonic clock [s]; None in a bare byte dump.
        data: The bytes read (DATA) or a UTF-8 note (OPEN, CLOSE).
    """

    kind: int
    host_time: float | None
    data: bytes


class RawLogWriter:
    """Append-only raw log, flushed to disk at least every ``flush_interval`` [s].

    Args:
        path: File to create (parent folders are made); an existing file is overwritten.
        meta: JSON-serialisable metadata for the header (port, baud rate, profile...).
        flush_interval: Longest time [s] a written record may sit in a buffer.
    """

    def __init__(self, path: str | Path, meta: dict | None = None, flush_interval: float = 1.0):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = open(self.path, "wb")  # noqa: SIM115 - closed by close()
        header = {"created_unix_s": time.time(), **(meta or {})}
        self._f.write(MAGIC + json.dumps(header).encode() + b"\n")
        self._flush_interval = flush_interval
        self._last_flush = time.monotonic()
        self.flush()

    def write(self, kind: int, data: bytes, host_time: float) -> None:
        """Append one record, flushing if the last flush is ``flush_interval`` old."""
        self._f.write(_REC.pack(kind, host_time, len(data)))
        self._f.write(data)
        self.maybe_flush()

    def maybe_flush(self) -> None:
        """Flush if the last flush is older than ``flush_interval`` (call it when idle too)."""
        if time.monotonic() - self._last_flush >= self._flush_interval:
            self.flush()

    def flush(self) -> None:
        """Push everything written so far to the disk."""
        if self._f.closed:
            return
        self._f.flush()
        os.fsync(self._f.fileno())
        self._last_flush = time.monotonic()

    def close(self) -> None:
        """Flush and close; safe to call twice."""
        if not self._f.closed:
            self.flush()
            self._f.close()

    def __enter__(self) -> RawLogWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_header(path: str | Path) -> dict | None:
    """The metadata of a raw log, or None for a bare byte dump."""
    with open(path, "rb") as f:
        if f.read(len(MAGIC)) != MAGIC:
            return None
        return json.loads(f.readline())


def read_records(path: str | Path) -> Iterator[Record]:
    """Yield the records of a raw log (or DATA chunks of a bare dump).

    Raises:
        ConfigError: The file does not exist or its header is unreadable.
    """
    try:
        f = open(path, "rb")  # noqa: SIM115 - closed in the finally below
    except OSError as exc:
        raise ConfigError(f"cannot read raw log {path}: {exc.strerror}") from None
    try:
        if f.read(len(MAGIC)) != MAGIC:
            f.seek(0)
            while chunk := f.read(_DUMP_CHUNK):
                yield Record(DATA, None, chunk)
            return
        try:
            json.loads(f.readline())
        except ValueError:
            raise ConfigError(f"raw log {path}: the metadata line is not JSON") from None
        while len(head := f.read(_REC.size)) == _REC.size:
            kind, host_time, n = _REC.unpack(head)
            data = f.read(n)
            if len(data) < n:
                return  # truncated by a crash mid-record: everything before it stands
            yield Record(kind, host_time, data)
    finally:
        f.close()


class RawLogReplay:
    """Replays a raw log through the same :class:`~hardware.link.LinkDecoder` as live.

    Args:
        path: The raw log (or a bare byte dump).
        max_gap_s: As for the live source; use the same value to reproduce a live run.
    """

    def __init__(self, path: str | Path, max_gap_s: float = DEFAULT_MAX_GAP_S) -> None:
        self.path = Path(path)
        self.link = LinkDecoder(max_gap_s)
        self.opens = 0

    def __iter__(self) -> Iterator[EncoderSample]:
        for rec in read_records(self.path):
            if rec.kind == DATA:
                yield from self.link.feed(rec.data, rec.host_time)
            elif rec.kind == OPEN:
                self.opens += 1
                self.link.reconnected()

    def stats(self) -> dict[str, int]:
        """Link statistics so far (see :meth:`hardware.link.LinkDecoder.stats`)."""
        return {**self.link.stats(), "reconnects": max(0, self.opens - 1)}


def replay_samples(
    path: str | Path, max_gap_s: float = DEFAULT_MAX_GAP_S
) -> Iterator[EncoderSample]:
    """The samples a live run decoded from the bytes recorded in ``path``, in order."""
    return iter(RawLogReplay(path, max_gap_s))
