"""What one test item may use: wall clock, memory, output. Sizes as people write them."""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

DEFAULT_TIMEOUT = 600.0  # s of wall clock per item
DEFAULT_MEMORY_LIMIT = 4 * 1024**3  # bytes resident in the process running the item
DEFAULT_OUTPUT_CAP = 1024 * 1024  # bytes of stdout and stderr kept per item
GRACE_S = 2.0  # past the wall-clock limit, time for SIGALRM to end the item politely


@dataclass(frozen=True)
class Limits:
    """0 (or less) switches a limit off."""

    timeout: float = DEFAULT_TIMEOUT
    memory: int = DEFAULT_MEMORY_LIMIT
    output: int = DEFAULT_OUTPUT_CAP


_SIZE = re.compile(r"^\s*([0-9]+(?:\.[0-9]*)?)\s*([kmgt]?)(?:i?b)?\s*$", re.IGNORECASE)


def parse_size(text: str) -> int:
    """Bytes from `4G`, `512MiB`, `800M`, `1.5GB`, `1000000` (binary multiples); 0 for
    `0`/`none`/`off` (no limit). ValueError otherwise."""
    if text.strip().lower() in ("none", "off", "0"):
        return 0
    m = _SIZE.match(text)
    if m is None:
        raise ValueError(f"not a size: {text!r} (e.g. 4G, 512M, none)")
    unit = m.group(2).lower()
    scale = 1024 ** ("kmgt".find(unit) + 1) if unit else 1
    return int(float(m.group(1)) * scale)


def size_text(n: float) -> str:
    for unit, scale in (("GiB", 1024**3), ("MiB", 1024**2), ("KiB", 1024)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{int(n)} B"


_PAGE = os.sysconf("SC_PAGE_SIZE") if hasattr(os, "sysconf") else 4096


def rss_bytes(pid: int) -> int | None:
    """The resident set size of process `pid` now (Linux /proc), or None if unknown."""
    try:
        with open(f"/proc/{pid}/statm", "rb") as f:
            return int(f.read().split()[1]) * _PAGE
    except (OSError, IndexError, ValueError):
        return None
