"""Real-time pacing: how late the simulation and communication loops wake, wall clock.

The thesis's two loops (section 4.4) on one TwoLoopPacer: the communication loop every
0.010 s encodes the latest measurements into their wire frames and decodes a telegram, as the
bench does per communication cycle; the simulation loop every 0.150 s integrates the Minerva
plant over the period at its default step. Lateness = wake-up time - deadline, per iteration.

    PYTHONPATH=$PWD python benchmarks/realtime_lateness.py [--seconds 20] [--full]
        [--scheduler fifo|normal] [--spin S]

--full runs the 60 s of the issue. Prints `realtime_lateness_p50_ms`, `_p99_ms`, `_max_ms`
(communication loop, every iteration) and `realtime_sim_lateness_*_ms` (simulation loop),
and `realtime_scheduler` (what the loop ran under).

The loop's work is small (about 0.1-0.4 ms of the 10 ms period); what makes it late on a
shared machine is waiting for a CPU after each sleep, up to a time slice of the ordinary
scheduler. `--scheduler fifo` (the default) runs the loop under SCHED_FIFO when the process
may (pacing.realtime_priority), as a HIL rig would; without the privilege it falls back to
the ordinary scheduler and prints `realtime_scheduler normal`. Measured on the 2-core
shared machine under a load of 3.5-4: p99 0.03 ms with fifo (60 s), 3.2 ms normal, 2.8 ms
normal with --spin 0.001 (busy-waiting does not win the CPU back from other processes). On a
quiet machine normal gives p99 about 0.1 ms and --spin 0.002 about 0.001 ms, for 20 % of a
core: so the pacer's spin stays 0 by default, an option for a dedicated bench computer.
"""

from __future__ import annotations

import argparse
import math
from contextlib import nullcontext

import numpy as np

from hilbench.protocol.measurement_frames import decode_measurement, encode_measurement
from hilbench.protocol.pacing import TwoLoopPacer, lateness_summary_ms, realtime_priority
from hilbench.protocol.telegram import Telegram, decode_telegram, encode_telegram
from hilbench.sensors.messages import DepthReading, DvlReading, HipapFix, ImuReading
from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import Plant


def _measurements(t: float) -> list:  # type: ignore[type-arg]
    return [
        DepthReading("pressure", t, t, True, 1.1e6, 100.0 + 0.01 * math.sin(t)),
        ImuReading("imu", t, t, True, 0.3, 0, 0.3, 0.01, 0.02, 0.0, 0.0, 0.001),
        DvlReading("dvl", t, t, True, True, 0.1, 0.0, 0.0, 0.1, 0.0, 0.0, (30, 30, 30, 30), 30),
        HipapFix("hipap", t, t, True, "B01", 1, 2, 3, 4, 100, 5, 6, 0.3, 1.4e9 + t),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="wall-clock seconds")
    parser.add_argument("--full", action="store_true", help="60 s, as the issue asks")
    parser.add_argument("--spin", type=float, default=0.0, help="s of busy-wait per deadline")
    parser.add_argument(
        "--scheduler",
        choices=("fifo", "normal"),
        default="fifo",
        help="fifo: SCHED_FIFO if allowed",
    )
    args = parser.parse_args()
    seconds = 60.0 if args.full else args.seconds

    plant = Plant(load_vessel("minerva-kirkeby-master"))
    h = plant.default_step
    x = plant.initial_state([0.0, 0.0, 100.0, 0.0, 0.0, 0.0])
    tau, current = np.array([20.0, 0, 0, 0, 0, 2.0]), np.array([0.2, 0.1, 0.0])
    x = plant.step(x, 0.0, h, tau, current)  # compile before the clock starts
    telegram = encode_telegram(Telegram(0, (0.1, -0.2, 0.3, 0.0, 0.5)))

    pacer = TwoLoopPacer(0.150, 0.010, spin=args.spin)
    sim_t = 0.0
    n = round(seconds / pacer.communication_period)
    with realtime_priority() if args.scheduler == "fifo" else nullcontext(False) as fifo:
        for _ in range(n):
            due = pacer.wait()
            for m in _measurements(sim_t):  # communication loop: frames out, telegram in
                decode_measurement(encode_measurement(m))
            decode_telegram(telegram)
            if due:  # simulation loop: one 0.150 s period of the plant
                for _ in range(round(pacer.simulation_period / h)):
                    x = plant.step(x, sim_t, h, tau, current)
                    sim_t += h
    comm = pacer.communication.summary_ms()
    sim = lateness_summary_ms(pacer.simulation_lateness)
    for name, s in (("realtime_lateness", comm), ("realtime_sim_lateness", sim)):
        for key in ("p50", "p99", "max"):
            print(f"{name}_{key}_ms {s[key]:.3f}")
    print(f"realtime_iterations {n}")
    print(f"realtime_scheduler {'fifo' if fifo else 'normal'}")


if __name__ == "__main__":
    main()
