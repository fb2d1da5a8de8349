"""Where the shipped fixtures and test program are: package data in an installed wheel
(`hilbench/data/`, copied there by setup.py's build step), the top-level folders of the
checkout otherwise (a source tree or an editable install)."""

from __future__ import annotations

import importlib.resources
from functools import cache
from pathlib import Path

SHIPPED_FOLDERS = ("fixtures", "testcases")


@cache
def shipped_root() -> Path:
    """The folder holding `fixtures/` and `testcases/` as shipped with this hilbench.

    A real file-system folder: hilbench's loaders read files by path and wheels are
    installed unpacked, so a zipped install is refused with a clear error."""
    packaged = importlib.resources.files("hilbench") / "data"
    if isinstance(packaged, Path) and _holds_shipped(packaged):
        return packaged
    checkout = Path(__file__).resolve().parents[2]
    if _holds_shipped(checkout):
        return checkout
    raise RuntimeError(
        f"hilbench's shipped fixtures and test cases are missing: neither {packaged} nor "
        f"{checkout} holds fixtures/ and testcases/ (a broken or zipped install?)"
    )


def _holds_shipped(folder: Path) -> bool:
    return all((folder / name).is_dir() for name in SHIPPED_FOLDERS)


def shipped_fixtures() -> Path:
    """The shipped fixture root: vessels/, propulsion/, sensors/, fmea/."""
    return shipped_root() / "fixtures"


def shipped_testcases() -> Path:
    """The shipped test program: functional/, fmea/, performance/, integration/."""
    return shipped_root() / "testcases"
