"""A statistical criterion: the share of seeds in which a criterion's check holds.

    - name: loss detected
      expect: raised(cs.alarm.thruster_failure_4, within=10 s, after=thruster_loss)
      over_seeds: {at_least: 0.95}          # in at least 95 % of seeds

Where a quantity is inherently random (the detection time of a lightly loaded thruster),
"every seed" is the wrong requirement and "at the case's seed" is luck. With
`hilbench run --seeds N` the bench counts the seeds whose per-seed check passed, k of n,
and judges the share k / n against `at_least`, reporting the sample count and the one-sided
95 % lower confidence bound on the share (Clopper-Pearson). With `confidence:` the verdict
is on that bound instead (a demonstration: 19 of 20 seeds cannot show 95 % at 95 %
confidence, 59 of 59 can). At a single seed only the per-seed check is judged; the share is
"not judged: needs --seeds N >= min_seeds".
"""

from __future__ import annotations

import math

from pydantic import Field, model_validator

from hilbench.scenario.base import Strict

MAX_SEEDS = 10_000  # a min_seeds beyond what any run can give is a typo


def default_min_seeds(at_least: float) -> int:
    """The fewest seeds at which the share differs from "every seed": n >= 1 / (1 - p), so
    that one failing seed may still pass (0.95: 20 seeds; 0.5: 2). At least 2."""
    return max(2, math.ceil(round(1.0 / (1.0 - at_least), 9)))


class OverSeeds(Strict):
    """`over_seeds:` of a criterion: its check must hold in a share of the seeds."""

    at_least: float = Field(
        gt=0, lt=1, description="share of seeds, in (0, 1), whose per-seed check must pass"
    )
    min_seeds: int | None = Field(
        None,
        ge=2,
        le=MAX_SEEDS,
        description="fewer seeds than this: not judged (default 1 / (1 - at_least), at least 2)",
    )
    confidence: float | None = Field(
        None,
        gt=0,
        lt=1,
        description="judge the one-sided lower confidence bound on the share at this level "
        "(Clopper-Pearson) instead of the observed share",
    )

    @model_validator(mode="after")
    def _fill_min_seeds(self) -> OverSeeds:
        if self.min_seeds is None:
            self.min_seeds = default_min_seeds(self.at_least)
        return self

    def seeds_needed(self) -> int:
        return self.min_seeds or default_min_seeds(self.at_least)
