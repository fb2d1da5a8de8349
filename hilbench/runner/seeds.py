"""Running every test item at several seeds: `hilbench run --seeds N`.

A verdict that flips with the seed says as much about the seed as about the control system.
With `--seeds N` every test item runs N times: at its own seed (the test case's `seed:`, or
`--seed`) and at N - 1 seeds derived from it, and each run is an item of its own whose id
ends in `[seed=S]`, so `hilbench run --seed S` reproduces it alone.

The k-th seed (k = 0 .. N - 1) is `base + SEED_STRIDE * k`: fixed, readable, and far apart
enough that a matrix over consecutive seeds (`seed: [11, 12, 13]`) never repeats one. Nearby
integers are no weaker than distant ones: the bench spreads every seed through numpy's
SeedSequence (sim/build.py), whose streams for different seeds are independent.
"""

from __future__ import annotations

import re

SEED_STRIDE = 1000
_SUFFIX = re.compile(r"\[seed=(\d+)\]$")


def derived_seeds(base: int, n: int) -> list[int]:
    """The n seeds an item runs at with `--seeds n`, its own first."""
    if n < 1:
        raise ValueError(f"--seeds needs a count of at least 1, got {n}")
    return [base + SEED_STRIDE * k for k in range(n)]


def seeded_id(item_id: str, seed: int) -> str:
    """`thruster-loss[thruster=4]` at seed 1003 -> `thruster-loss[thruster=4][seed=1003]`."""
    return f"{item_id}[seed={seed}]"


def split_seeded_id(item_id: str) -> tuple[str, int | None]:
    """The item id without its `[seed=S]` suffix, and S (None when there is none)."""
    match = _SUFFIX.search(item_id)
    if match is None:
        return item_id, None
    return item_id[: match.start()], int(match.group(1))
