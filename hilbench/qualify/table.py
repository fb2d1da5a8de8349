"""The qualification result: which test items catch which mutant."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jinja2

CAUGHT = ("failed", "error")


@dataclass
class Qualification:
    items: list[str]
    fast: bool = False  # each mutant stopped at its first catch: "weak tests" is unknown
    mutants: list[tuple[str, str]] = field(default_factory=list)  # (id, description)
    matrix: dict[str, dict[str, str]] = field(default_factory=dict)  # mutant -> item -> status

    def add(self, mutant: str, description: str, statuses: dict[str, str]) -> None:
        self.mutants.append((mutant, description))
        self.matrix[mutant] = dict(statuses)

    def catchers(self, mutant: str) -> list[str]:
        return [i for i in self.items if self.matrix[mutant].get(i) in CAUGHT]

    @property
    def total(self) -> int:
        return len(self.mutants)

    @property
    def caught(self) -> int:
        return sum(1 for m, _ in self.mutants if self.catchers(m))

    def uncaught(self) -> list[str]:
        return [m for m, _ in self.mutants if not self.catchers(m)]

    def weak_tests(self) -> list[str]:
        """Items that caught no mutant ([] with `fast`: most items never ran)."""
        if self.fast:
            return []
        return [
            i
            for i in self.items
            if not any(self.matrix[m].get(i) in CAUGHT for m, _ in self.mutants)
        ]

    def lines(self) -> list[str]:
        width = max((len(m) for m, _ in self.mutants), default=6)
        out = [f"{'mutant':{width}s}  caught by"]
        for m, _ in self.mutants:
            who = self.catchers(m)
            out.append(f"{m:{width}s}  {', '.join(who) if who else 'NOT CAUGHT'}")
        if self.uncaught():
            out.append("gaps (no test catches): " + ", ".join(self.uncaught()))
        if self.fast:
            out.append("weak tests: not known with --fast (each mutant stopped at its first catch)")
        elif self.weak_tests():
            out.append("weak tests (catch nothing): " + ", ".join(self.weak_tests()))
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            "items": self.items,
            "mutants": [
                {"id": m, "description": d, "caught_by": self.catchers(m)} for m, d in self.mutants
            ],
            "matrix": self.matrix,
            "score": {"caught": self.caught, "total": self.total},
            "uncaught": self.uncaught(),
            "weak_tests": self.weak_tests(),
        }


def write_html(q: Qualification, path: Path) -> Path:
    env = jinja2.Environment(loader=jinja2.PackageLoader("hilbench.qualify", "."), autoescape=True)
    html = env.get_template("qualify.html").render(q=q, caught=CAUGHT)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(html, encoding="utf-8")
    return path
