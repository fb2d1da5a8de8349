"""The tokenizer of the criteria language (hand-written: user text is never eval'd).

Tokens: numbers with an optional unit (`10 s`, `0.3 m`, `5 deg`, `1e-3`), dotted names
(`truth.north`, `cmd.thruster.1`), strings in single or double quotes, the keywords
`and or not true false`, and the operators `+ - * / ** < <= > >= == != = ( ) ,`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from hilbench.scenario.units import UNIT_NAMES, UNITS

MAX_EXPRESSION_CHARS = 4000

KEYWORDS = frozenset({"and", "or", "not", "true", "false"})
OPERATORS = ("**", "<=", ">=", "==", "!=", "+", "-", "*", "/", "<", ">", "=", "(", ")", ",")

_NUMBER = re.compile(r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:\.(?:[A-Za-z_][A-Za-z0-9_]*|[0-9]+))*")
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_SPACE = re.compile(r"\s+")


class ExpressionError(ValueError):
    """A mistake in an expression; `offset` is the 0-based character position in its text."""

    def __init__(self, message: str, offset: int | None = None) -> None:
        self.message = message
        self.offset = offset
        where = f" (at character {offset + 1})" if offset is not None else ""
        super().__init__(message + where)


@dataclass(frozen=True)
class Token:
    kind: str  # "number" | "name" | "string" | "op" | "keyword" | "end"
    text: str
    pos: int
    value: float | str | None = None  # number (SI, unit applied) or string contents
    unit: str | None = None


def tokenize(text: str) -> list[Token]:
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ExpressionError(f"expression longer than {MAX_EXPRESSION_CHARS} characters")
    tokens: list[Token] = []
    i = 0
    while i < len(text):
        c = text[i]
        if c.isspace():
            i = _SPACE.match(text, i).end()  # type: ignore[union-attr]
            continue
        m = _NUMBER.match(text, i)
        if m:
            tokens.append(_number_with_unit(text, m))
            i = tokens[-1].pos + len(tokens[-1].text)
            continue
        m = _NAME.match(text, i)
        if m:
            word = m.group()
            kind = "keyword" if word in KEYWORDS else "name"
            tokens.append(Token(kind, word, i))
            i = m.end()
            continue
        if c in "'\"":
            end = text.find(c, i + 1)
            if end < 0:
                raise ExpressionError("string not closed", i)
            tokens.append(Token("string", text[i : end + 1], i, text[i + 1 : end]))
            i = end + 1
            continue
        op = next((o for o in OPERATORS if text.startswith(o, i)), None)
        if op is None:
            raise ExpressionError(f"unexpected character {c!r}", i)
        tokens.append(Token("op", op, i))
        i += len(op)
    tokens.append(Token("end", "", len(text)))
    return tokens


def _number_with_unit(text: str, m: re.Match[str]) -> Token:
    """A number, and the unit right after it if there is one (`10 s`, `2 deg/s`)."""
    start, value = m.start(), _finite(float(m.group()), m.group(), m.start())
    j = _SPACE.match(text, m.end())
    k = j.end() if j else m.end()
    w = _WORD.match(text, k)
    if w is None or w.group() in KEYWORDS or text.startswith(".", w.end()):
        return Token("number", m.group(), start, value)
    name = w.group()
    per = _WORD.match(text, w.end() + 1) if text.startswith("/", w.end()) else None
    if per is not None and f"{name}/{per.group()}" in UNITS:
        name, end = f"{name}/{per.group()}", per.end()
    else:
        end = w.end()
    if name not in UNITS:
        raise ExpressionError(f"unknown unit {name!r}; known units are {UNIT_NAMES}", k)
    si = _finite(value * UNITS[name].factor, text[start:end], start)
    return Token("number", text[start:end], start, si, name)


def _finite(value: float, written: str, pos: int) -> float:
    """A number too large for a float is infinite, and an infinite limit always passes."""
    if not math.isfinite(value):
        raise ExpressionError(
            f"{written} is not a finite number (too large for a float); numbers must be "
            "finite (an infinite limit always passes)",
            pos,
        )
    return value
