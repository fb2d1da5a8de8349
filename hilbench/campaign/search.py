"""Bisection for the largest value of a parameter at which every criterion still passes.

At each point of the space: probe `low` first (a vehicle that fails there, after a failure
that takes its position keeping away, costs one sample); then halve the bracket [pass, fail]
until it is no wider than the tolerance. `high` is probed only when every probe below it
passed, so it is never assumed to fail. The limit is the largest passing value found: the
true limit lies in [limit, limit + tolerance). Monotonic pass/fail in the parameter is the
search's assumption (more current is never easier); a probe that errors counts as not
passing, and the row says why.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from hilbench.campaign.spec import Search


def _tidy(x: float) -> float:
    return float(f"{x:.10g}")


@dataclass
class Bisection:
    group: int
    point: dict[str, Any]
    spec: Search
    lo: float | None = None  # largest value known to pass
    hi: float | None = None  # smallest value known to fail
    probes: list[tuple[float, bool]] = field(default_factory=list)
    done: bool = False
    outcome: str = ""  # within | below_range | above_range

    def next_value(self) -> float | None:
        """The next value to probe, or None when the search has ended."""
        s = self.spec
        if self.done:
            return None
        if not self.probes:
            return s.low
        lo = self.lo if self.lo is not None else s.low
        hi = self.hi if self.hi is not None else s.high
        if hi - lo <= s.tolerance:
            if self.hi is None:  # every probe passed: now high itself
                return s.high
            return None
        return _tidy((lo + hi) / 2)

    def record(self, value: float, passed: bool) -> None:
        s = self.spec
        self.probes.append((value, passed))
        if passed:
            self.lo = value if self.lo is None else max(self.lo, value)
        else:
            self.hi = value if self.hi is None else min(self.hi, value)
        if not passed and value == s.low:
            self.done, self.outcome = True, "below_range"
        elif passed and value == s.high:
            self.done, self.outcome = True, "above_range"
        elif self.next_value() is None:
            self.done, self.outcome = True, "within"

    def result(self) -> dict[str, Any]:
        return {
            "group": self.group,
            **{f"p_{k}": v for k, v in self.point.items()},
            "limit": self.lo,  # None: fails even at low
            "fails_at": self.hi,  # None: passes even at high
            "outcome": self.outcome,
            "probes": len(self.probes),
        }
