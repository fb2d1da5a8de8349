"""Text from test cases and control systems made safe to show: control characters and
bidirectional overrides written as escapes.

A NUL or an ANSI escape in a title can cut or recolour a console line; a right-to-left
override (U+202E) makes a reader see other text than the file holds (the "Trojan Source"
trick). Tab and newline are kept; every other C0 and C1 control character, DEL, the
bidirectional embeddings, overrides and isolates (U+202A-202E, U+2066-2069) and the
direction marks (U+200E, U+200F, U+061C) are shown as `\\x1b` or `\\u202e`.

    visible("Loss\\u202e 1")  -> "Loss\\\\u202e 1"
"""

from __future__ import annotations

import re

UNSAFE = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069]")


def _escape(m: re.Match[str]) -> str:
    code = ord(m.group())
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def visible(text: str) -> str:
    """text with every unsafe character written as its escape (tab and newline kept)."""
    return UNSAFE.sub(_escape, text) if UNSAFE.search(text) else text


def first_unsafe(text: str) -> str | None:
    """The escape of the first unsafe character of text (None: there is none)."""
    m = UNSAFE.search(text)
    return None if m is None else _escape(m)
