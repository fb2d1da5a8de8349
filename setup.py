"""One packaging step beyond pyproject.toml: the shipped fixtures and test program go into the
wheel as package data, `hilbench/data/fixtures/` and `hilbench/data/testcases/`.

In the checkout they stay where a reader looks for them, at the top level (`fixtures/`,
`testcases/`); `hilbench.project.shipped_root()` finds them in either place. An editable
install (`pip install -e .`) reads them from the checkout, so nothing is copied for it.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

SHIPPED = ("fixtures", "testcases")  # top-level folders of the checkout
PACKAGE_DATA = Path("hilbench") / "data"  # where they land inside the package


class BuildWithShippedData(build_py):
    """build_py, then the shipped folders copied into the built package."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        here = Path(__file__).resolve().parent
        for name in SHIPPED:
            target = Path(self.build_lib) / PACKAGE_DATA / name
            shutil.rmtree(target, ignore_errors=True)
            shutil.copytree(
                here / name, target, ignore=shutil.ignore_patterns("__pycache__", "*.pyc")
            )


setup(cmdclass={"build_py": BuildWithShippedData})
