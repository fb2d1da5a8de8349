"""Regenerate the screenshot of a report's item page in docs/report.md.

    python scripts/report_screenshots.py [--case testcases/fmea/dvl-lost-during-move.yaml]

Runs the case (about a minute), takes the item's section of the report with its style
sheet into a page of its own and screenshots it with Debian's chromium (`apt-get install
chromium`) into docs/images/report-item.png. Prints the image's path.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "images" / "report-item.png"
RUN = "import sys; from hilbench.cli import main; sys.exit(main())"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", default="testcases/fmea/dvl-lost-during-move.yaml")
    parser.add_argument("--height", type=int, default=3800, help="px of the page shot")
    args = parser.parse_args()
    chromium = shutil.which("chromium")
    if chromium is None:
        print("report_screenshots: chromium not found (apt-get install chromium)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "run"
        subprocess.run(
            [sys.executable, "-c", RUN, "run", args.case, "--out", str(run)],
            cwd=ROOT,
            check=True,
        )
        html = (run / "index.html").read_text(encoding="utf-8")
        style = re.search(r"<style>.*?</style>", html, re.S)
        article = re.search(r'<article class="item".*?</article>', html, re.S)
        if style is None or article is None:
            print("report_screenshots: no item in the report", file=sys.stderr)
            return 2
        page = Path(tmp) / "item.html"
        page.write_text(
            f"<!DOCTYPE html><html><head><meta charset='utf-8'>{style.group()}</head>"
            f"<body>{article.group()}</body></html>",
            encoding="utf-8",
        )
        OUT.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            [
                chromium,
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--hide-scrollbars",
                f"--screenshot={OUT}",
                f"--window-size=1000,{args.height}",
                str(page),
            ],
            check=True,
            capture_output=True,
            timeout=120,
        )
    print(OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
