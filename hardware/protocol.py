"""The wire protocol, device to host: COBS frames with a CRC, as pure functions on bytes.

Every frame is sent as ``00 cobs(payload + crc) 00``: a delimiter before *and* after it, so a
corrupted delimiter costs only its own frame. The CRC is CRC-16/CCITT-FALSE over the payload,
big-endian after it; payload fields are little-endian. Payload layouts:

SAMPLE (17 bytes)::

    0 u8 version<<4 | type   1 u16 seq   3 u32 t_us   7 i32 left   11 i32 right   15 u16 flags

HELLO (25 bytes)::

    0 u8 version<<4 | type   1 u16 seq   3 u32 t_us   7 u32 boot_id   11 u8 reset_reason
    12 u8 fw_major   13 u8 fw_minor   14 u8 fw_patch   15 u16 counts_per_rev (encoder shaft)
    17 u16 belt_wheel_teeth   19 u16 belt_encoder_teeth   21 u32 sample_period_us

``seq`` counts every frame of either type. :class:`StreamDecoder` turns arbitrary chunks of a
byte stream into frames; it never raises, its buffer is bounded, and it counts what it rejected.
"""

from __future__ import annotations

import struct
from binascii import crc_hqx
from collections import Counter
from typing import NamedTuple

from cobs.cobs import DecodeError
from cobs.cobs import decode as _cobs_decode
from cobs.cobs import encode as _cobs_encode

PROTOCOL_VERSION = 1
TYPE_SAMPLE = 1
TYPE_HELLO = 2
_SAMPLE_VT = (PROTOCOL_VERSION << 4) | TYPE_SAMPLE
_HELLO_VT = (PROTOCOL_VERSION << 4) | TYPE_HELLO

#: SAMPLE flags.
FLAG_FIRST_AFTER_BOOT = 0x0001
FLAG_FRAMES_DROPPED = 0x0002  # the device could not queue one or more frames before this one
FLAG_SAMPLER_LATE = 0x0004  # this sample was latched more than 1.5 periods after the last one
FLAG_COUNTER_FAULT = 0x0008  # a count step beyond what the wheel can physically do

_SAMPLE = struct.Struct("<BHIiiH")
_HELLO = struct.Struct("<BHIIBBBBHHHI")
SAMPLE_PAYLOAD_LEN = _SAMPLE.size  # 17
HELLO_PAYLOAD_LEN = _HELLO.size  # 25
#: Longest COBS body the decoder accepts: the largest payload + CRC + one COBS code byte.
MAX_ENCODED_LEN = HELLO_PAYLOAD_LEN + 2 + 1

_U16 = 0xFFFF
_U32 = 0xFFFFFFFF


class SampleFrame(NamedTuple):
    """A decoded SAMPLE frame: both counters latched back to back at ``t_us``.

    Attributes:
        seq: Frame sequence number [-], 16-bit, wraps.
        t_us: Device clock when the counts were latched [us], 32-bit, wraps every 71.6 min.
        left: Left cumulative count [counts], signed 32-bit, free-running, wraps.
        right: Right cumulative count [counts], signed 32-bit.
        flags: Bit set of ``FLAG_*``.
    """

    seq: int
    t_us: int
    left: int
    right: int
    flags: int


class HelloFrame(NamedTuple):
    """A decoded HELLO frame, sent at boot and once a second.

    Attributes:
        seq: Frame sequence number [-].
        t_us: Device clock [us].
        boot_id: Random number drawn at boot; a new one means the counts restarted.
        reset_reason: The ESP-IDF ``esp_reset_reason_t`` value of the last reset.
        fw_version: Firmware version (major, minor, patch).
        counts_per_rev: Counts per encoder-shaft revolution [counts] (PPR x decoding, 2400).
        belt_wheel_teeth: Teeth of the wheel-side pulley (100).
        belt_encoder_teeth: Teeth of the encoder-side pulley (20).
        sample_period_us: Sampling period [us].
    """

    seq: int
    t_us: int
    boot_id: int
    reset_reason: int
    fw_version: tuple[int, int, int]
    counts_per_rev: int
    belt_wheel_teeth: int
    belt_encoder_teeth: int
    sample_period_us: int

    @property
    def counts_per_wheel_rev(self) -> float:
        """Counts per wheel revolution [counts]: encoder counts x belt ratio (12,000)."""
        return self.counts_per_rev * self.belt_wheel_teeth / self.belt_encoder_teeth


Frame = SampleFrame | HelloFrame


def _to_i32(value: int) -> int:
    return ((value + 0x80000000) & _U32) - 0x80000000


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF); ``crc16(b"123456789") == 0x29B1``."""
    return crc_hqx(data, 0xFFFF)


def frame_payload(payload: bytes) -> bytes:
    """Wrap a payload for the wire: ``00 cobs(payload + crc_be) 00``."""
    return b"\x00" + _cobs_encode(payload + crc16(payload).to_bytes(2, "big")) + b"\x00"


def encode_sample(seq: int, t_us: int, left: int, right: int, flags: int = 0) -> bytes:
    """Encode a SAMPLE frame with its delimiters.

    Args:
        seq: Sequence number; any int, sent modulo 2**16.
        t_us: Device time [us]; any int, sent modulo 2**32.
        left: Left cumulative count [counts]; any int, sent modulo 2**32 as i32.
        right: Right cumulative count [counts]; likewise.
        flags: ``FLAG_*`` bits.

    Returns:
        The frame bytes, delimiters included.
    """
    payload = _SAMPLE.pack(
        _SAMPLE_VT, seq & _U16, t_us & _U32, _to_i32(left), _to_i32(right), flags & _U16
    )
    return frame_payload(payload)


def encode_hello(hello: HelloFrame) -> bytes:
    """Encode a HELLO frame with its delimiters (``seq`` and ``t_us`` are taken modulo)."""
    major, minor, patch = hello.fw_version
    payload = _HELLO.pack(
        _HELLO_VT,
        hello.seq & _U16,
        hello.t_us & _U32,
        hello.boot_id & _U32,
        hello.reset_reason,
        major,
        minor,
        patch,
        hello.counts_per_rev,
        hello.belt_wheel_teeth,
        hello.belt_encoder_teeth,
        hello.sample_period_us,
    )
    return frame_payload(payload)


def encode_frame(frame: Frame) -> bytes:
    """Encode either frame type with its delimiters."""
    if isinstance(frame, HelloFrame):
        return encode_hello(frame)
    return encode_sample(*frame)


def decode_body(body: bytes) -> Frame | str:
    """Decode one COBS body (the bytes between two delimiters).

    Returns:
        The frame, or the reason it was rejected: ``"oversize"``, ``"cobs"``, ``"length"``,
        ``"crc"``, ``"version"`` or ``"type"``. Never raises.
    """
    if len(body) > MAX_ENCODED_LEN:
        return "oversize"
    try:
        raw = _cobs_decode(body)
    except DecodeError:
        return "cobs"
    n = len(raw)
    if n < 3:
        return "length"
    # A CRC without reflection or final XOR leaves a zero remainder over data + CRC (big-endian).
    if crc_hqx(raw, 0xFFFF):
        return "crc"
    vt = raw[0]
    if vt == _SAMPLE_VT:
        return SampleFrame._make(_SAMPLE.unpack_from(raw)[1:]) if n == 19 else "length"
    if vt == _HELLO_VT:
        if n != HELLO_PAYLOAD_LEN + 2:
            return "length"
        f = _HELLO.unpack_from(raw)
        return HelloFrame(f[1], f[2], f[3], f[4], (f[5], f[6], f[7]), f[8], f[9], f[10], f[11])
    return "version" if vt >> 4 != PROTOCOL_VERSION else "type"


class StreamDecoder:
    """Streaming frame decoder: feed it chunks of any size, get whole frames back.

    Never raises on any input; holds at most ``MAX_ENCODED_LEN`` undelimited bytes (a longer
    run is dropped and counted as one ``"oversize"`` rejection). ``rejected`` counts bodies
    rejected per reason; empty bodies (back-to-back delimiters) are normal and not counted.
    """

    def __init__(self) -> None:
        self.frames = 0
        self.bytes = 0
        self.rejected: Counter[str] = Counter()
        self._buf = b""
        self._skipping = False  # inside an oversize run: drop bytes up to the next delimiter

    @property
    def buffered(self) -> int:
        """Bytes held for an unfinished frame (never more than ``MAX_ENCODED_LEN``)."""
        return len(self._buf)

    def reset(self) -> None:
        """Forget a partial frame (for instance after the port was reopened)."""
        self._buf = b""
        self._skipping = False

    def feed(self, chunk: bytes) -> list[Frame]:
        """Decode every frame completed by ``chunk``; keep the unfinished tail."""
        self.bytes += len(chunk)
        parts = (self._buf + chunk).split(b"\x00")
        tail = parts.pop()
        if self._skipping and parts:
            parts[0] = b""
            self._skipping = False
        if len(tail) > MAX_ENCODED_LEN:
            if not self._skipping:
                self.rejected["oversize"] += 1
            self._skipping = True
            tail = b""
        self._buf = tail
        out: list[Frame] = []
        append = out.append
        rejected = self.rejected
        for body in parts:
            if not body:
                continue
            result = decode_body(body)
            if result.__class__ is str:
                rejected[result] += 1
            else:
                append(result)
        self.frames += len(out)
        return out
