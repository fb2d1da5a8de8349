"""Campaign throughput with 2 local workers over that with 1: the same 16 samples
(Minerva holding station for --seconds in 16 currents) run twice into fresh directories.

    PYTHONPATH=$PWD python benchmarks/campaign_scaling.py [--seconds 20] [--workers 2]

prints `campaign_1_worker <samples/s>`, `campaign_N_workers <samples/s>` and
`campaign_scaling <ratio>` (the issue's target: >= 1.8 with 2 workers on 2 free cores).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from hilbench.campaign.executors import LocalExecutor
from hilbench.campaign.run import run_campaign
from hilbench.campaign.spec import load_campaign

ROOT = Path(__file__).resolve().parents[1]
CAMPAIGN = """\
id: scaling
template: {template}
parameters:
  duration: {{set: [duration]}}
  direction: {{set: [environment.current.direction]}}
  speed: {{set: [environment.current.speed]}}
grid:
  duration: [{seconds}]
  direction: [0, 45, 90, 135, 180, 225, 270, 315]
  speed: [0.1, 0.2]
"""


def throughput(path: Path, workers: int) -> float:
    with tempfile.TemporaryDirectory() as out:
        c = load_campaign(path)
        t0 = time.perf_counter()
        summary = run_campaign(c, Path(out), LocalExecutor(workers, c.attempts))
        return summary.ran / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated s per sample")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scaling.yaml"
        template = ROOT / "campaigns" / "templates" / "minerva-hold.yaml"
        path.write_text(CAMPAIGN.format(template=template, seconds=args.seconds))
        one = throughput(path, 1)
        many = throughput(path, args.workers)
    print(f"campaign_1_worker {one:.3f}")
    print(f"campaign_{args.workers}_workers {many:.3f}")
    print(f"campaign_scaling {many / one:.2f}")


if __name__ == "__main__":
    main()
