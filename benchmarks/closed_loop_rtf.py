"""Real-time factor of the closed loop, one core: plant, sensors, link, the reference DP
system and the campaign's logging (the log streamed to disk as a campaign sample's is),
beside the plant alone measured in the same run.

Minerva holding station at 100 m in a 0.2 m/s current (campaigns/templates/minerva-hold.yaml,
which it holds: the run goes to its end), for --seconds of simulated time, after one short
run that loads every compiled kernel.

    PYTHONPATH=$PWD python benchmarks/closed_loop_rtf.py [--seconds 300]

prints `closed_loop_rtf <value>` and `plant_rtf <value>` (simulated s per wall s).
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from hilbench.campaign.space import make_sample, template_doc, validate_sample
from hilbench.campaign.spec import load_campaign
from hilbench.runner import execute
from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import BREAKDOWN_TERMS, Plant

ROOT = Path(__file__).resolve().parents[1]
CAMPAIGN = """\
id: rtf
template: {template}
parameters:
  duration: {{set: [duration]}}
  speed: {{set: [environment.current.speed]}}
grid: {{duration: [{seconds}], speed: [0.2]}}
"""


def closed_loop(seconds: float) -> tuple[float, float]:
    """(simulated s, wall s) of one closed-loop run as a campaign sample runs it."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "rtf.yaml"
        template = ROOT / "campaigns" / "templates" / "minerva-hold.yaml"
        path.write_text(CAMPAIGN.format(template=template, seconds=seconds))
        c = load_campaign(path)
        doc = template_doc(c)
        case = validate_sample(
            c, doc, make_sample(c, doc, {"duration": seconds, "speed": 0.2}, 0, None)
        )
        wall0 = time.perf_counter()
        outcome = execute.simulate(case, run_dir=Path(tmp) / "run", seed=None, timeout=0)
        wall = time.perf_counter() - wall0
        assert outcome.status is None, outcome.reason
        return outcome.sim_time, wall


def plant_only(seconds: float) -> float:
    """The plant's real-time factor alone (as benchmarks/plant_rtf.py measures it)."""
    plant = Plant(load_vessel("minerva-kirkeby-master"))
    h = plant.default_step
    n = round(seconds / h)
    x = plant.initial_state([0.0, 0.0, 100.0, 0.0, 0.0, 0.0])
    tau, current = np.zeros(6), np.zeros(3)
    plant.step(x, 0.0, h, tau, current)
    states = np.empty((n + 1, 12))
    forces = np.empty((n, len(BREAKDOWN_TERMS), 6))
    wall0 = time.perf_counter()
    for i in range(n):
        t = i * h
        current[0], current[1] = 0.2 * math.cos(0.001 * t), 0.2 * math.sin(0.001 * t)
        x = plant.step(x, t, h, tau, current, None, (2.0, 3.0))
        states[i + 1] = x
        forces[i] = plant.breakdown.array
    return n * h / (time.perf_counter() - wall0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=300.0, help="simulated seconds")
    args = parser.parse_args()
    closed_loop(5.0)  # every kernel compiled or loaded, every fixture module imported
    sim, wall = closed_loop(args.seconds)
    print(f"closed_loop_rtf {sim / wall:.0f}")
    print(f"plant_rtf {plant_only(args.seconds):.0f}")


if __name__ == "__main__":
    main()
