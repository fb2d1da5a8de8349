"""Model uncertainty: seeded multiplicative errors on the plant's parameters.

The thesis's HIL system lets the user add modelling errors in the "Vessel Parameters" tab
(appendix B.2.4); the plant then differs from the nominal model the control system knows.
Here each selected entry is multiplied by a factor drawn uniformly from `spread`
(default [0.7, 1.3]). Factors on M_A and D_L are drawn per entry of the upper triangle and
mirrored, so the matrices stay symmetric (eq. 3.4); zero entries stay zero.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hilbench.frames import Mat6, Vec6

KNOWN = ("M_A", "D_L", "D_NL", "mass", "buoyancy")


def _ones6() -> Mat6:
    return np.ones((6, 6))


@dataclass(frozen=True)
class UncertaintyFactors:
    """Multiplicative factors; all ones means the plant equals the nominal model."""

    M_A: Mat6 = field(default_factory=_ones6)
    D_L: Mat6 = field(default_factory=_ones6)
    D_NL: Vec6 = field(default_factory=lambda: np.ones(6))
    mass: float = 1.0  # on M_RB and W
    buoyancy: float = 1.0  # on B

    @staticmethod
    def draw(
        rng: np.random.Generator,
        spread: tuple[float, float] = (0.7, 1.3),
        which: Iterable[str] = ("M_A", "D_L", "D_NL"),
    ) -> UncertaintyFactors:
        """Factors drawn from U(spread) for the named parameters, ones elsewhere.

        The draw order is fixed (M_A, D_L, D_NL, mass, buoyancy, each only if selected), so
        the same generator state gives the same factors.
        """
        chosen = set(which)
        unknown = chosen - set(KNOWN)
        if unknown:
            raise ValueError(f"unknown uncertain parameter(s) {sorted(unknown)}; known: {KNOWN}")
        lo, hi = spread
        if not 0 < lo <= hi:
            raise ValueError(f"spread must satisfy 0 < low <= high, got {spread}")

        def symmetric() -> Mat6:
            upper = np.triu(rng.uniform(lo, hi, size=(6, 6)))
            return upper + np.triu(upper, 1).T

        return UncertaintyFactors(
            M_A=symmetric() if "M_A" in chosen else _ones6(),
            D_L=symmetric() if "D_L" in chosen else _ones6(),
            D_NL=rng.uniform(lo, hi, size=6) if "D_NL" in chosen else np.ones(6),
            mass=float(rng.uniform(lo, hi)) if "mass" in chosen else 1.0,
            buoyancy=float(rng.uniform(lo, hi)) if "buoyancy" in chosen else 1.0,
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain lists and floats, for the run record."""
        return {
            "M_A": self.M_A.tolist(),
            "D_L": self.D_L.tolist(),
            "D_NL": self.D_NL.tolist(),
            "mass": self.mass,
            "buoyancy": self.buoyancy,
        }

    @staticmethod
    def from_dict(data: dict[str, Any]) -> UncertaintyFactors:
        return UncertaintyFactors(
            M_A=np.array(data["M_A"], dtype=float).reshape(6, 6),
            D_L=np.array(data["D_L"], dtype=float).reshape(6, 6),
            D_NL=np.array(data["D_NL"], dtype=float).reshape(6),
            mass=float(data["mass"]),
            buoyancy=float(data["buoyancy"]),
        )
