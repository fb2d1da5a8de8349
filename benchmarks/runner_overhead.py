"""Per-item overhead of the runner: collection, setup, saving and judging a trivial 1 s case.

Prints `runner_overhead_ms <value>`: the wall time per item of `hilbench run` on N items of
a 1 s test case, less the time the same items spend simulating (measured in the same run
from each item's record). Target: below 200 ms. Run: python benchmarks/runner_overhead.py
"""

from __future__ import annotations

import argparse
import json
import tempfile
import textwrap
import time
from pathlib import Path

from hilbench.cli import main

CASE = """
id: trivial-{i}
vessel: minerva-kirkeby-master
initial: {{north: 0, east: 0, depth: 50, heading: 0}}
duration: 1 s
events:
  - {{name: dp_on, at: 0 s, command: {{mode: dp, setpoint: {{north: 0, east: 0, depth: 50}}}}}}
criteria:
  - name: still there
    expect: final(truth.down) > 40 m
"""


def main_benchmark(items: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "cases"
        folder.mkdir()
        for i in range(items + 1):
            (folder / f"t{i:03d}.yaml").write_text(textwrap.dedent(CASE.format(i=i)))
        # warm-up: numba kernels, imports
        main(
            [
                "run",
                str(folder / "t000.yaml"),
                "--out",
                str(Path(tmp) / "warm"),
                "--hilbench-no-report",
                "-p",
                "no:cacheprovider",
                "-q",
            ]
        )
        (folder / "t000.yaml").unlink()
        out = Path(tmp) / "out"
        start = time.perf_counter()
        main(
            [
                "run",
                str(folder),
                "--out",
                str(out),
                "--hilbench-no-report",
                "-p",
                "no:cacheprovider",
                "-q",
            ]
        )
        wall = time.perf_counter() - start
        record = json.loads((out / "record.json").read_text())
        simulating = sum(item["wall_time"] for item in record["items"])
        return (wall - simulating) / items * 1000.0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--items", type=int, default=20)
    args = parser.parse_args()
    overhead = main_benchmark(args.items)
    print(f"runner_overhead_ms {overhead:.1f}")
