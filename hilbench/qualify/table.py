"""The qualification result: which test items catch which mutant, at which seeds.

A mutant is *caught* when at every seed some item fails or errors against it: a gate that
catches a bug at one seed and not another catches it by luck (it is *seed-dependent*). A
catch is *marginal* when every failing criterion of every catching item is within
`MARGINAL_SHARE` of its limit (3.06 m against 3 m): the program still catches the bug, but a
little difference in tuning would let it through.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jinja2

CAUGHT = ("failed", "error")
MARGINAL_SHARE = 0.10  # of the limit: a failing value closer than this is a marginal catch


@dataclass
class SeedRun:
    seed: str  # "case" for each case's own seed, "case+1000" for the next (runner/seeds.py)
    statuses: dict[str, str]  # item -> status
    margins: dict[str, float | None] = field(default_factory=dict)
    """item -> how far its most decisive failing criterion is past its limit, as a share of
    the limit (None: a verdict with no value against a limit, never marginal)."""

    def catchers(self) -> list[str]:
        return sorted(i for i, s in self.statuses.items() if s in CAUGHT)

    def marginal(self) -> bool:
        """Caught, and only by values within MARGINAL_SHARE of their limits."""
        who = self.catchers()
        if not who:
            return False
        for item in who:
            if self.statuses[item] == "error":
                return False  # an error is no near miss
            share = self.margins.get(item)
            if share is None or share >= MARGINAL_SHARE:
                return False
        return True


@dataclass
class Qualification:
    items: list[str]
    fast: bool = False  # each mutant stopped at its first catch: "weak tests" is unknown
    mutants: list[tuple[str, str]] = field(default_factory=list)  # (id, description)
    runs: dict[str, list[SeedRun]] = field(default_factory=dict)  # mutant -> one per seed

    def add(
        self,
        mutant: str,
        description: str,
        statuses: dict[str, str],
        seed: str = "case",
        margins: dict[str, float | None] | None = None,
    ) -> None:
        if mutant not in self.runs:
            self.mutants.append((mutant, description))
            self.runs[mutant] = []
        self.runs[mutant].append(SeedRun(seed, dict(statuses), dict(margins or {})))

    @property
    def matrix(self) -> dict[str, dict[str, str]]:
        """mutant -> item -> the status that counts: caught at any seed shows as caught."""
        out: dict[str, dict[str, str]] = {}
        for m, runs in self.runs.items():
            row: dict[str, str] = {}
            for run in runs:
                for item, status in run.statuses.items():
                    if row.get(item) not in CAUGHT:
                        row[item] = status
            out[m] = row
        return out

    def catchers(self, mutant: str) -> list[str]:
        row = self.matrix[mutant]
        return [i for i in self.items if row.get(i) in CAUGHT]

    def is_caught(self, mutant: str) -> bool:
        runs = self.runs[mutant]
        return bool(runs) and all(run.catchers() for run in runs)

    def seed_dependent(self) -> list[str]:
        return [m for m, _ in self.mutants if not self.is_caught(m) and self.catchers(m)]

    def marginal(self) -> list[str]:
        """Caught mutants whose catch is marginal at one seed or more."""
        return [
            m
            for m, _ in self.mutants
            if self.is_caught(m) and any(run.marginal() for run in self.runs[m])
        ]

    @property
    def seeds(self) -> list[str]:
        return [run.seed for run in next(iter(self.runs.values()), [])]

    @property
    def total(self) -> int:
        return len(self.mutants)

    @property
    def caught(self) -> int:
        return sum(1 for m, _ in self.mutants if self.is_caught(m))

    def uncaught(self) -> list[str]:
        return [m for m, _ in self.mutants if not self.is_caught(m)]

    def weak_tests(self) -> list[str]:
        """Items that caught no mutant ([] with `fast`: most items never ran)."""
        if self.fast:
            return []
        matrix = self.matrix
        return [
            i for i in self.items if not any(matrix[m].get(i) in CAUGHT for m, _ in self.mutants)
        ]

    def lines(self) -> list[str]:
        width = max((len(m) for m, _ in self.mutants), default=6)
        out = [f"{'mutant':{width}s}  caught by"]
        marginal, dependent = set(self.marginal()), set(self.seed_dependent())
        for m, _ in self.mutants:
            who = self.catchers(m)
            note = (
                " (marginal)"
                if m in marginal
                else " (at some seeds only)"
                if m in dependent
                else ""
            )
            out.append(f"{m:{width}s}  {', '.join(who) if who else 'NOT CAUGHT'}{note}")
        if self.uncaught():
            out.append("gaps (not caught at every seed): " + ", ".join(self.uncaught()))
        if marginal:
            out.append(
                f"marginal catches (failing values within {MARGINAL_SHARE:.0%} of their "
                f"limits): {len(marginal)}/{max(self.caught, 1)}: " + ", ".join(sorted(marginal))
            )
        if self.fast:
            out.append("weak tests: not known with --fast (each mutant stopped at its first catch)")
        elif self.weak_tests():
            out.append("weak tests (catch nothing): " + ", ".join(self.weak_tests()))
        return out

    def to_dict(self) -> dict[str, Any]:
        marginal = set(self.marginal())
        return {
            "items": self.items,
            "seeds": self.seeds,
            "mutants": [
                {
                    "id": m,
                    "description": d,
                    "caught": self.is_caught(m),
                    "marginal": m in marginal,
                    "caught_by": self.catchers(m),
                    "per_seed": [
                        {"seed": r.seed, "caught_by": r.catchers(), "marginal": r.marginal()}
                        for r in self.runs[m]
                    ],
                }
                for m, d in self.mutants
            ],
            "matrix": self.matrix,
            "score": {
                "caught": self.caught,
                "total": self.total,
                "marginal": len(marginal),
                "marginal_share": MARGINAL_SHARE,
            },
            "uncaught": self.uncaught(),
            "seed_dependent": self.seed_dependent(),
            "weak_tests": self.weak_tests(),
        }


def write_html(q: Qualification, path: Path) -> Path:
    env = jinja2.Environment(loader=jinja2.PackageLoader("hilbench.qualify", "."), autoescape=True)
    html = env.get_template("qualify.html").render(q=q, caught=CAUGHT, share=MARGINAL_SHARE)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(html, encoding="utf-8")
    return path
