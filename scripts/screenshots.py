"""Regenerate the screenshots of docs/package.md from a real test package.

    PYTHONPATH=. python scripts/screenshots.py [--work DIR]

Builds the example project (hilbench.package.example: one FMEA case, a FAT on a mutant
control system, the retest on the reference one), writes its package with
`hilbench package`, and saves

    docs/images/package-procedure.png   a test procedure as the HTML shows it (Chromium)
    docs/images/package-pdf-page.png    page 2 of test-procedures.pdf (pdftoppm, poppler-utils)

Needs Chromium (apt-get install -y chromium) and pdftoppm (apt-get install -y poppler-utils).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from hilbench.cli import main as hilbench
from hilbench.package.example import build_example
from hilbench.package.pdf import screenshot

IMAGES = Path(__file__).resolve().parents[1] / "docs" / "images"


def run(work: Path) -> int:
    build_example(work)
    out = work / "package"
    code = hilbench(
        [
            "package",
            str(work / "fat"),
            str(work / "retest"),
            "--program",
            str(work / "program.yaml"),
            "--out",
            str(out),
        ]
    )
    if code != 0:
        print(f"hilbench package exited {code}", file=sys.stderr)
        return code
    IMAGES.mkdir(parents=True, exist_ok=True)
    page = (out / "test-procedures.html").resolve().as_uri()
    # the whole first screen: title block, change log, the list, the first procedure
    shot = screenshot(page, IMAGES / "package-procedure.png", 1000, 2200)
    print(f"wrote {shot}")
    pdftoppm = shutil.which("pdftoppm")
    if pdftoppm is None:
        print("pdftoppm not found (apt-get install -y poppler-utils)", file=sys.stderr)
        return 1
    target = IMAGES / "package-pdf-page"
    subprocess.run(
        [
            pdftoppm,
            "-png",
            "-r",
            "70",
            "-f",
            "2",
            "-l",
            "2",
            "-singlefile",
            str(out / "test-procedures.pdf"),
            str(target),
        ],
        check=True,
    )
    print(f"wrote {target}.png")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--work", help="folder for the example project (default: a temporary one)")
    args = parser.parse_args()
    if args.work:
        return run(Path(args.work))
    with tempfile.TemporaryDirectory(prefix="hilbench-screenshots-") as tmp:
        return run(Path(tmp))


if __name__ == "__main__":
    sys.exit(main())
