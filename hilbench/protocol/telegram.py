"""The 28-byte thruster telegram ("telebuf", thesis 4.4.1) the control system sends.

The thesis's telebuf carries every signal NTNU's ROVs accept, of which the simulator uses
only the thrust commands; its bit layout is not published, so hilbench defines its own
(docs/protocol.md repeats this table). All multi-byte integers are big-endian.

  byte  0      0xA5, start of telegram
  byte  1      0x01, layout version
  bytes 2-3    uint16 sequence counter: the lockstep step number modulo 65536
  byte  4      uint8 enable mask: bit i set = thruster slot i carries a command
  byte  5      reserved, 0x00
  bytes 6-21   eight int16 commands, slot 0 first: round(c * 32767) for c in [-1, 1];
               positive = thrust along the thruster's `direction` (forward), -32768 invalid;
               a slot whose enable bit is clear must hold 0
  bytes 22-25  reserved, 0x00
  bytes 26-27  CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final XOR)
               of bytes 0-25

Slot i is the i-th thruster of ControlConfig.thrusters (the vessel fixture's order).
Commands outside [-1, 1] are saturated by the encoder (the thrusters saturate anyway).
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass

from hilbench.protocol.errors import ProtocolError

TELEGRAM_BYTES = 28
START = 0xA5
VERSION = 0x01
SLOTS = 8
SCALE = 32767
_LAYOUT = struct.Struct(">BBHBB8h4xH")  # 1+1+2+1+1+16+4+2 = 28
assert _LAYOUT.size == TELEGRAM_BYTES


def crc16_ccitt_bitwise(data: bytes) -> int:
    """CRC-16/CCITT-FALSE bit by bit, as the standard defines it: the oracle of the table."""
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
    return crc


def _crc_table() -> tuple[int, ...]:
    """The CRC register after shifting each possible top byte through the eight steps."""
    table = []
    for top in range(256):
        crc = top << 8
        for _ in range(8):
            crc = (((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)) & 0xFFFF
        table.append(crc)
    return tuple(table)


_CRC_TABLE = _crc_table()


def crc16_ccitt(data: bytes) -> int:
    """CRC-16/CCITT-FALSE; crc16_ccitt(b"123456789") == 0x29B1 (the standard check value).

    A byte at a time through a 256-entry table (the same register as the bit loop of
    crc16_ccitt_bitwise, eight times fewer steps: both ends compute one per telegram)."""
    crc = 0xFFFF
    table = _CRC_TABLE
    for byte in data:
        crc = ((crc << 8) & 0xFFFF) ^ table[(crc >> 8) ^ byte]
    return crc


@dataclass(frozen=True)
class Telegram:
    sequence: int  # 0..65535
    commands: tuple[float | None, ...]  # per slot, None = slot not enabled; len <= 8


def encode_telegram(t: Telegram) -> bytes:
    if not 0 <= t.sequence <= 0xFFFF:
        raise ProtocolError(f"telegram: sequence {t.sequence} outside 0-65535")
    if len(t.commands) > SLOTS:
        raise ProtocolError(f"telegram: {len(t.commands)} thrusters, the layout has {SLOTS}")
    mask, counts = 0, [0] * SLOTS
    for i, c in enumerate(t.commands):
        if c is None:
            continue
        if not math.isfinite(c):
            raise ProtocolError(f"telegram: thruster slot {i} command {c!r} is not finite")
        mask |= 1 << i
        counts[i] = round(min(1.0, max(-1.0, c)) * SCALE)
    body = _LAYOUT.pack(START, VERSION, t.sequence, mask, 0, *counts, 0)[:-2]
    return body + struct.pack(">H", crc16_ccitt(body))


def decode_telegram(data: bytes) -> Telegram:
    if len(data) != TELEGRAM_BYTES:
        raise ProtocolError(f"telegram: {len(data)} bytes, expected {TELEGRAM_BYTES}")
    start, version, sequence, mask, reserved, *rest = _LAYOUT.unpack(data)
    counts, crc = rest[:SLOTS], rest[SLOTS]
    if start != START:
        raise ProtocolError(f"telegram: start byte 0x{start:02X}, expected 0x{START:02X}")
    computed = crc16_ccitt(data[:26])
    if crc != computed:
        raise ProtocolError(f"telegram: CRC 0x{crc:04X} does not match computed 0x{computed:04X}")
    if version != VERSION:
        raise ProtocolError(f"telegram: layout version {version}, this bench speaks {VERSION}")
    if reserved != 0 or data[22:26] != b"\x00\x00\x00\x00":
        raise ProtocolError("telegram: reserved bytes 5 and 22-25 must be zero")
    commands: list[float | None] = []
    for i, count in enumerate(counts):
        enabled = bool(mask >> i & 1)
        if count == -32768 or (not enabled and count != 0):
            raise ProtocolError(f"telegram: slot {i} holds {count} (invalid for its mask bit)")
        commands.append(count / SCALE if enabled else None)
    last = max((i for i, c in enumerate(commands) if c is not None), default=-1)
    return Telegram(sequence=sequence, commands=tuple(commands[: last + 1]))


def telegram_from_commands(sequence: int, ids: list[str], commands: dict[str, float]) -> bytes:
    """A ControlOutput's {id: command} in the slots of `ids` (ControlConfig.thrusters order)."""
    unknown = set(commands) - set(ids)
    if unknown:
        raise ProtocolError(f"telegram: thruster ids {sorted(unknown)} not in the layout {ids}")
    return encode_telegram(Telegram(sequence, tuple(commands.get(i) for i in ids)))


def commands_from_telegram(t: Telegram, ids: list[str]) -> dict[str, float]:
    if len(t.commands) > len(ids):
        raise ProtocolError(f"telegram: slot {len(t.commands) - 1} enabled, vessel has {len(ids)}")
    return {ids[i]: c for i, c in enumerate(t.commands) if c is not None}
