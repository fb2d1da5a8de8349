"""Real-time factor of the full plant: simulated seconds per wall-clock second, one core.

Minerva (Kirkeby master), a current turning slowly in NED, the Morison umbilical, the force
breakdown and the state logged every step into preallocated arrays (linear cost), at the
plant's default step, for 600 simulated seconds (after one step to compile the kernel).

    PYTHONPATH=$PWD python benchmarks/plant_rtf.py [--seconds 600] [--vessel NAME]

prints `plant_rtf <value>`.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import BREAKDOWN_TERMS, Plant

# N, N m in BODY: surge and turn, sway and dive, reverse and turn back, hover against buoyancy
THRUST_PATTERN = (
    (80.0, 0.0, 0.0, 0.0, 0.0, 10.0),
    (0.0, -40.0, 20.0, 0.0, 0.0, 0.0),
    (-60.0, 0.0, 0.0, 0.0, 0.0, -10.0),
    (0.0, 0.0, 5.0, 0.0, 0.0, 0.0),
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=600.0, help="simulated seconds")
    parser.add_argument("--vessel", default="minerva-kirkeby-master")
    args = parser.parse_args()

    plant = Plant(load_vessel(args.vessel))
    h = plant.default_step
    n = round(args.seconds / h)
    x = plant.initial_state([0.0, 0.0, 60.0, 0.0, 0.0, 0.0])
    plant.step(x, 0.0, h, np.zeros(6), np.zeros(3))  # compile (or load the cached kernel)

    states = np.empty((n + 1, 12))
    forces = np.empty((n, len(BREAKDOWN_TERMS), 6))
    states[0] = x
    tau = np.zeros(6)
    current = np.zeros(3)
    wall0 = time.perf_counter()
    for i in range(n):
        t = i * h
        # a slowly turning 0.3 m/s current and a thrust that changes every 20 s
        direction = 0.001 * t
        current[0], current[1] = 0.3 * math.cos(direction), 0.3 * math.sin(direction)
        tau[:] = THRUST_PATTERN[int(t // 20.0) % len(THRUST_PATTERN)]
        x = plant.step(x, t, h, tau, current, None, (2.0, 3.0))
        states[i + 1] = x
        forces[i] = plant.breakdown.array
    wall = time.perf_counter() - wall0
    print(f"plant_rtf {n * h / wall:.0f}")


if __name__ == "__main__":
    main()
