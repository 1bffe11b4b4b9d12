"""Raw logs: what is written is on disk within the flush interval, and reads back exactly."""

import time

import pytest

from hardware import rawlog
from hardware.link import LinkDecoder
from hardware.protocol import encode_sample
from odometry.errors import ConfigError


def test_records_round_trip_with_header(tmp_path):
    path = tmp_path / "run.wcraw"
    with rawlog.RawLogWriter(path, {"port": "/dev/x", "max_gap_s": 60.0}) as w:
        w.write(rawlog.OPEN, b"/dev/x", 1.0)
        w.write(rawlog.DATA, bytes(range(256)), 1.5)
        w.write(rawlog.CLOSE, b"lost", 2.0)
    assert rawlog.read_header(path)["max_gap_s"] == 60.0
    assert list(rawlog.read_records(path)) == [
        rawlog.Record(rawlog.OPEN, 1.0, b"/dev/x"),
        rawlog.Record(rawlog.DATA, 1.5, bytes(range(256))),
        rawlog.Record(rawlog.CLOSE, 2.0, b"lost"),
    ]


def test_data_reaches_the_disk_within_the_flush_interval(tmp_path):
    path = tmp_path / "run.wcraw"
    w = rawlog.RawLogWriter(path, flush_interval=0.2)
    try:
        size0 = path.stat().st_size
        w.write(rawlog.DATA, b"x" * 100, 0.0)
        # Buffered for now: the file on disk has not grown (so the next check can fail).
        assert path.stat().st_size == size0
        time.sleep(0.25)
        w.maybe_flush()  # the reader thread calls this on every idle read timeout
        # Record header (13 bytes) + 100 data bytes are on disk, the writer still open.
        assert path.stat().st_size == size0 + 13 + 100
    finally:
        w.close()


def test_truncated_last_record_keeps_everything_before_it(tmp_path):
    path = tmp_path / "run.wcraw"
    with rawlog.RawLogWriter(path) as w:
        w.write(rawlog.DATA, b"complete", 1.0)
        w.write(rawlog.DATA, b"cut short by a crash", 2.0)
    path.write_bytes(path.read_bytes()[:-5])
    assert [r.data for r in rawlog.read_records(path)] == [b"complete"]


def test_bare_byte_dump_replays(tmp_path):
    frames = b"".join(encode_sample(k, 5000 * k, 3 * k, 4 * k) for k in range(3000))
    path = tmp_path / "dump.bin"
    path.write_bytes(frames)  # as `cat /dev/ttyUSB0 > dump.bin` would leave it
    samples = list(rawlog.replay_samples(path))
    assert [s.left_ticks for s in samples] == [3 * k for k in range(3000)]


def test_replay_equals_decoding_the_bytes_directly(tmp_path):
    chunks = [encode_sample(k, 5000 * k, k, -k) for k in range(50)]
    path = tmp_path / "run.wcraw"
    with rawlog.RawLogWriter(path) as w:
        for k, c in enumerate(chunks):
            w.write(rawlog.DATA, c, 0.01 * k)
    link = LinkDecoder()
    direct = [s for k, c in enumerate(chunks) for s in link.feed(c, 0.01 * k)]
    assert list(rawlog.replay_samples(path)) == direct


def test_missing_log_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="cannot read raw log"):
        list(rawlog.read_records(tmp_path / "nope.wcraw"))
