"""PDF printed from the same HTML by a real browser engine: Chromium headless.

Chromium lays out `@page` (A4, margins, the page-number margin boxes) and repeats a
table's thead on every page, as a browser printing the HTML would; no second layout
engine is involved. It is looked up as $HILBENCH_CHROMIUM, else `chromium`,
`chromium-browser`, `google-chrome` on PATH (Debian: `apt-get install chromium`).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
TIMEOUT_S = 180.0


class PdfUnavailable(Exception):  # noqa: N818 (a state of the machine, as users see it)
    pass


def find_chromium() -> str | None:
    given = os.environ.get("HILBENCH_CHROMIUM")
    if given:
        return given if Path(given).is_file() else shutil.which(given)
    for name in CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


def chromium_args(browser: str, html: Path, pdf: Path, profile: Path) -> list[str]:
    return [
        browser,
        "--headless",
        "--no-sandbox",  # containers and CI runners without user namespaces
        "--disable-gpu",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        "--no-pdf-header-footer",  # the page numbers are our own @page margin boxes
        f"--print-to-pdf={pdf}",
        html.resolve().as_uri(),
    ]


def print_pdf(html: Path, pdf: Path, timeout: float = TIMEOUT_S) -> Path:
    """Print `html` to `pdf`; PdfUnavailable (with what to do) when Chromium is missing or
    fails."""
    browser = find_chromium()
    if browser is None:
        raise PdfUnavailable(
            "no Chromium found for the PDF (looked for $HILBENCH_CHROMIUM, "
            + ", ".join(CANDIDATES)
            + "); install it (Debian/Ubuntu: apt-get install -y chromium) or give "
            "--no-pdf; the HTML is written"
        )
    pdf.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix="hilbench-chromium-") as profile:
        try:
            done = subprocess.run(
                chromium_args(browser, html, pdf, Path(profile)),
                capture_output=True,
                timeout=timeout,
                check=False,
                stdin=subprocess.DEVNULL,
            )
        except subprocess.TimeoutExpired:
            raise PdfUnavailable(f"{browser} did not print {html} within {timeout:g} s") from None
        except OSError as exc:
            raise PdfUnavailable(f"{browser}: cannot start: {exc.strerror}") from None
    if done.returncode != 0 or not pdf.is_file() or pdf.stat().st_size == 0:
        tail = done.stderr.decode("utf-8", "replace").strip().splitlines()[-3:]
        raise PdfUnavailable(
            f"{browser} failed to print {html} (exit {done.returncode}): " + " | ".join(tail)
        )
    return pdf


def screenshot(html_uri: str, png: Path, width: int = 1000, height: int = 1300) -> Path:
    """A PNG of a page as a screen shows it (docs screenshots)."""
    browser = find_chromium()
    if browser is None:
        raise PdfUnavailable("no Chromium found for the screenshot")
    with tempfile.TemporaryDirectory(prefix="hilbench-chromium-") as profile:
        args = chromium_args(browser, Path("x"), Path("x"), Path(profile))[:-2]
        args = [a for a in args if a != "--no-pdf-header-footer"]
        args += [
            f"--screenshot={png}",
            f"--window-size={width},{height}",
            "--hide-scrollbars",
            html_uri,
        ]
        subprocess.run(
            args, capture_output=True, timeout=TIMEOUT_S, check=False, stdin=subprocess.DEVNULL
        )
    if not png.is_file():
        raise PdfUnavailable(f"{browser} wrote no screenshot {png}")
    return png
