"""The copy of hilbench inside a vessel FMU, from a checkout and from a wheel install."""

from __future__ import annotations

from pathlib import Path

from hilbench.fmi.export import copy_hilbench


def _tree(root: Path, files: list[str]) -> None:
    for name in files:
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(name)


def test_from_a_wheel_the_package_data_is_copied_once(tmp_path: Path) -> None:
    # a wheel: site-packages/hilbench/data/{fixtures,testcases} inside the package itself
    here = tmp_path / "site" / "hilbench"
    _tree(here, ["__init__.py", "data/fixtures/vessels/v.yaml", "data/testcases/a.yaml"])
    copy_hilbench(here, here / "data", tmp_path / "out")
    assert (tmp_path / "out" / "data" / "fixtures" / "vessels" / "v.yaml").read_text()
    assert (tmp_path / "out" / "data" / "testcases" / "a.yaml").is_file()


def test_from_a_checkout_the_data_beside_the_package_is_added(tmp_path: Path) -> None:
    checkout = tmp_path / "repo"
    _tree(checkout, ["hilbench/__init__.py", "fixtures/vessels/v.yaml", "testcases/a.yaml"])
    copy_hilbench(checkout / "hilbench", checkout, tmp_path / "out")
    assert (tmp_path / "out" / "__init__.py").is_file()
    assert (tmp_path / "out" / "data" / "fixtures" / "vessels" / "v.yaml").is_file()
    assert (tmp_path / "out" / "data" / "testcases" / "a.yaml").is_file()
