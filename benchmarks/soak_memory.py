"""Peak memory of an 8-hour station-keeping case run end to end, and the size of its log.

Prints `soak_peak_rss_mb <value>` (the peak resident set of the `hilbench run` process or
of any process it started: simulation, judging and the HTML report) and `soak_log_mb
<value>` (logs/<item>.parquet), with the resident set sampled along the way, so that a log
kept in memory shows as growth.
Target: below 1 GB. The case is testcases/functional/station-keeping-calm.yaml with its
duration set to --seconds (default 28,800 s); at ~50-200x real time it takes minutes.
Run: python benchmarks/soak_memory.py [--seconds 28800]
"""

from __future__ import annotations

import argparse
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "testcases" / "functional" / "station-keeping-calm.yaml"


def soak_case(folder: Path, seconds: float) -> Path:
    text = CASE.read_text(encoding="utf-8")
    text, n = re.subn(r"(?m)^duration: .*$", f"duration: {seconds:g} s", text)
    assert n == 1, "the shipped case has one duration line"
    text = re.sub(r"(?m)^id: .*$", "id: soak", text)
    path = folder / "soak.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def rss_mb(pid: int) -> float | None:
    """The largest resident set among `pid` and its descendants (an item may run in a
    process of its own)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
        children = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
    except OSError:
        return None
    found = re.search(r"VmRSS:\s+(\d+) kB", status)
    sizes = [int(found.group(1)) / 1024] if found else []
    sizes += [mb for child in children if (mb := rss_mb(int(child))) is not None]
    return max(sizes, default=None)


def run(seconds: float, sample_every: float) -> tuple[float, float, list[tuple[float, float]]]:
    with tempfile.TemporaryDirectory() as tmp:
        case, out = soak_case(Path(tmp), seconds), Path(tmp) / "out"
        cli = "import sys; from hilbench.cli import main; sys.exit(main(sys.argv[1:]))"
        command = [sys.executable, "-c", cli, "run", str(case), "--out", str(out)]
        command += ["--timeout", "0", "-p", "no:cacheprovider", "-q"]  # 0: no wall limit
        start = time.perf_counter()
        child = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL)
        samples: list[tuple[float, float]] = []
        while child.poll() is None:
            time.sleep(sample_every)
            if (mb := rss_mb(child.pid)) is not None:
                samples.append((time.perf_counter() - start, mb))
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # KiB on Linux
        if child.returncode not in (0, 1):
            raise SystemExit(f"hilbench run exited with {child.returncode}")
        log = out / "logs" / "soak.parquet"
        return peak, log.stat().st_size / 1e6, samples


def main_benchmark() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=28_800.0, help="simulated s")
    parser.add_argument("--sample-every", type=float, default=10.0, help="wall s between samples")
    args = parser.parse_args()
    start = time.perf_counter()
    peak, log_mb, samples = run(args.seconds, args.sample_every)
    wall = time.perf_counter() - start
    step = max(1, len(samples) // 12)
    profile = " ".join(f"{t:.0f}s:{mb:.0f}" for t, mb in samples[::step])
    print(f"# {args.seconds:g} simulated s in {wall:.0f} s wall; RSS MB along the way: {profile}")
    print(f"soak_peak_rss_mb {peak:.1f}")
    print(f"soak_log_mb {log_mb:.1f}")


if __name__ == "__main__":
    main_benchmark()
