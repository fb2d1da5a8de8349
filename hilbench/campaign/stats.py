"""Campaign statistics: pass probability with its confidence bounds, and sensitivity.

A criterion's pass probability is estimated from n independent samples with k passes;
its 95 % interval is Wilson's score interval (Wilson 1927; Brown, Cai and DasGupta 2001,
eq. 4) or the exact Clopper-Pearson interval (Clopper and Pearson 1934), which is never
narrower than its nominal coverage. Sensitivity of a criterion to a parameter is Spearman's
rank correlation between the parameter's values and the criterion's measured values: it
sees any monotonic dependence, not only a linear one, and ignores the units.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval: (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def clopper_pearson(k: int, n: int, alpha: float = 0.05) -> tuple[float, float]:
    """Exact interval from the beta distribution: B(a/2; k, n-k+1), B(1-a/2; k+1, n-k)."""
    if n == 0:
        return (0.0, 1.0)
    lo = 0.0 if k == 0 else float(stats.beta.ppf(alpha / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(stats.beta.ppf(1 - alpha / 2, k + 1, n - k))
    return (lo, hi)


def spearman(x: np.ndarray, y: np.ndarray) -> float | None:
    """Spearman's rank correlation over the pairs where both are finite; None when either
    does not vary or fewer than 3 pairs remain."""
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    rho = stats.spearmanr(x, y).statistic
    return None if not np.isfinite(rho) else float(rho)
