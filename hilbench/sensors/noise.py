"""Coloured sensor error: the first-order Gauss-Markov process, discretised exactly.

    dx/dt = -x / T + w          (stationary std sigma)
    x_k+1 = a x_k + sqrt(1 - a^2) sigma w_k,   a = exp(-dt / T),  w_k ~ N(0, 1)

The exact step keeps the statistics independent of the (possibly irregular) sample interval
dt, the trap REFERENCE.md notes in peers that step it with unscaled noise. T = 0 is white.
The first value is drawn from the stationary distribution, so there is no start-up transient.
"""

from __future__ import annotations

import math


class GaussMarkov:
    """One scalar Gauss-Markov error with std `sigma` and time constant `T` (s)."""

    def __init__(self, sigma: float, T: float) -> None:
        self.sigma = sigma
        self.T = T
        self.x = 0.0
        self._t: float | None = None

    def step(self, t: float, w: float) -> float:
        """The error at time t, given a standard-normal draw w."""
        first = self._t is None
        a = 0.0 if self.T <= 0.0 or first else math.exp(-(t - (self._t or 0.0)) / self.T)
        self.x = a * self.x + self.sigma * math.sqrt(1.0 - a * a) * w
        self._t = t
        return self.x
