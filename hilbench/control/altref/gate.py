"""The position-fix gate: a median test for wild points, a level test for a drifting reference.

Two questions are asked of each HiPAP innovation e (fix minus the estimate at the fix's time):

1. *Wild point?* |e - median(last innovations)| > g_w, with
   g_w = max(g_min, k sigma_fix) + 3 sigma_DR. Centring on the median of the recent
   innovations (accepted or not) makes an isolated outlier stand out while a lasting offset
   (the estimate, not the sensor, moved) becomes the median within a few fixes and passes.
2. *Drifting reference?* |mean of the last N innovations| > g_L, with
   g_L = g_0 + 3 sigma_fix / sqrt(N) + 3 sigma_DR(N T). A reference that drifts slowly drags
   the estimate with it; the filter's lag shows as a lasting innovation level, which honest
   noise averages away. While the level stays above the gate the fixes are not fused.
   The test runs only while bottom track aids the velocity: only then is dead reckoning
   good enough over the window to outvote the reference (with the water track the current
   is itself learnt from the fixes; without a DVL the model's velocity is).

sigma_fix combines the HiPAP's own expected accuracy and the ship's position error that each
fix carries; sigma_DR is how far dead reckoning can have gone since the last accepted fix
(its growth rate depends on the velocity aiding), so the gate opens again when the
estimate, not the sensor, is the suspect.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from hilbench.control.altref.config import Gate
from hilbench.frames import Vec3


@dataclass
class Verdict:
    accept: bool
    wild: bool
    drifting: bool
    d: float  # m, distance from the median centre
    level: float  # m, innovation level


class FixGate:
    def __init__(self, tuning: Gate) -> None:
        self.tuning = tuning
        self.recent: deque[Vec3] = deque(maxlen=tuning.median_of)
        self.level_of: deque[Vec3] = deque(maxlen=tuning.level_window)
        self.sigmas: deque[float] = deque(maxlen=tuning.level_window)
        self.drifting = False
        self.enabled = True

    def reset_level(self) -> None:
        self.level_of.clear()
        self.sigmas.clear()
        self.drifting = False

    def judge(
        self,
        e: Vec3,
        accuracy: float,
        drift_rate: float,
        age: float,
        fix_period: float,
        level_test: bool,
    ) -> Verdict:
        t = self.tuning
        sigma_fix = math.hypot(accuracy, t.position_reference_sigma)
        sigma_dr = drift_rate * age
        self.recent.append(e)
        centre = np.median(np.array(self.recent), axis=0)
        d = float(np.hypot(*(e - centre)))
        g_w = max(t.wild_min, t.wild_sigmas * sigma_fix) + 3.0 * sigma_dr
        wild = self.enabled and len(self.recent) >= 3 and d > g_w
        if not level_test:
            self.reset_level()
        elif not wild:
            self.level_of.append(e)
            self.sigmas.append(sigma_fix)
        level = float(np.hypot(*np.mean(np.array(self.level_of), axis=0))) if self.level_of else 0
        n = len(self.level_of)
        span = n * fix_period
        g_l = (
            t.level_min
            + 3.0 * float(np.mean(self.sigmas or [sigma_fix])) / math.sqrt(max(n, 1))
            + 3.0 * drift_rate * span
            + 3.0 * sigma_dr
        )
        if self.enabled and n >= self.level_of.maxlen // 2 and level > g_l:  # type: ignore[operator]
            self.drifting = True
        elif level < 0.5 * g_l:
            self.drifting = False
        self.drifting = self.drifting and self.enabled
        return Verdict(not wild and not self.drifting, wild, self.drifting, d, level)
