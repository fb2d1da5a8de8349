"""Strict parsing of the ASCII number fields every text format here shares.

Python's float() accepts '1_0', ' 1', 'nan' and 'inf'; a wire field must not. A field is an
optional sign, digits, an optional fraction and nothing else.
"""

from __future__ import annotations

import math
import re

from hilbench.protocol.errors import ProtocolError

_DECIMAL = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)")
_INTEGER = re.compile(r"[+-]?\d+")
SENSOR_NAME = re.compile(r"[A-Za-z0-9_.-]{1,32}")  # a sensor's name in a measurement frame
_CONTROL = re.compile(r"[\x00-\x09\x0b\x0c\x0e-\x1f\x7f]")  # all but CR and LF
MAX_FIELD_CHARS = 32  # no honest number on these links is longer
_FIXED = tuple(f"%.{d}f" for d in range(13))  # printf formats of the encoders' decimals
_ZERO = tuple("0." + "0" * d for d in range(13))  # zero (and a rounded -0) at d decimals


def parse_float(text: str, what: str) -> float:
    """A decimal field as float; `what` names the field in the error ("$GPGGA hdop")."""
    if len(text) > MAX_FIELD_CHARS or not _DECIMAL.fullmatch(text):
        raise ProtocolError(f"{what}: expected a decimal number, got {text[:40]!r}")
    return float(text)


def parse_optional_float(text: str, what: str) -> float | None:
    """An empty field is None ("not updated"), anything else must be a decimal number."""
    return None if text == "" else parse_float(text, what)


def parse_int(text: str, what: str) -> int:
    if len(text) > MAX_FIELD_CHARS or not _INTEGER.fullmatch(text):
        raise ProtocolError(f"{what}: expected an integer, got {text[:40]!r}")
    return int(text)


def format_float(value: float, decimals: int, what: str) -> str:
    """Fixed-point text for an encoder; a NaN or infinity has no wire form."""
    if not math.isfinite(value):
        raise ProtocolError(f"{what}: cannot encode non-finite value {value!r}")
    if 0 <= decimals < len(_FIXED):
        text = _FIXED[decimals] % value  # the digits of f"{value:.{decimals}f}", no spec parse
        return _ZERO[decimals] if text.lstrip("-").strip("0.") == "" else text
    text = f"{value:.{decimals}f}"
    return "0." + "0" * decimals if text.lstrip("-").strip("0.") == "" else text


def format_optional(value: float | None, decimals: int, what: str) -> str:
    """None or NaN ("no value") is an empty field, as NMEA's null field; infinity is an error."""
    return "" if value is None or math.isnan(value) else format_float(value, decimals, what)


def ascii_text(data: bytes, what: str) -> str:
    """Decode wire bytes as printable ASCII (control characters other than CR LF rejected)."""
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError as exc:
        raise ProtocolError(f"{what}: non-ASCII byte at offset {exc.start}") from None
    bad = _CONTROL.search(text)
    if bad:
        raise ProtocolError(
            f"{what}: control character 0x{ord(bad.group()):02x} at offset {bad.start()}"
        )
    return text
