"""'did you mean': the known names nearest to a misspelt one.

difflib finds typos (`truth.noth`); a name whose words are right but in another order
(`cs.alarm.dvl_lost` for `cs.alarm.sensor_lost_dvl`) it misses, so names holding every word
of the given one come first.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable

_WORD = re.compile(r"[._]")


def _words(name: str) -> set[str]:
    return set(_WORD.split(name)) - {""}


def similar_names(name: str, known: Iterable[str], n: int = 3) -> list[str]:
    names = list(known)
    words = _words(name)
    same_words = sorted((k for k in names if words <= _words(k)), key=lambda k: (len(k), k))
    close = difflib.get_close_matches(name, names, n=n)
    return list(dict.fromkeys([*same_words[:n], *close]))[:n]


def did_you_mean(name: str, known: Iterable[str]) -> str:
    close = similar_names(name, known)
    return f"; did you mean {', '.join(close)}?" if close else ""
