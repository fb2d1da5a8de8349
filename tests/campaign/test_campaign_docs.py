"""docs/campaigns.md's example campaign runs as written, and its error message is the one
the loader gives."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from hilbench.campaign.spec import load_campaign
from hilbench.yamlload import InputError
from tests.campaign.conftest import ROOT, cli

DOC = ROOT / "docs" / "campaigns.md"


def example() -> str:
    blocks = re.findall(r"```yaml\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)
    return next(b for b in blocks if b.startswith("id: current-check"))


def project(tmp_path: Path, text: str) -> Path:
    folder = tmp_path / "campaigns"
    (folder / "templates").mkdir(parents=True)
    shutil.copy(ROOT / "campaigns" / "templates" / "minerva-hold.yaml", folder / "templates")
    path = folder / "current-check.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_example_campaign_runs_as_the_doc_says(tmp_path: Path) -> None:
    pytest.importorskip("duckdb", reason="the campaign extra: pip install hilbench[campaign]")
    path = project(tmp_path, example())
    out = tmp_path / "out"
    done = cli("campaign", str(path), "--out", str(out), "--workers", "2", "-q", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    q = cli(
        "campaign", "query", str(out), "SELECT p_speed, status FROM samples ORDER BY 1", "--csv"
    )
    # 0.2 m/s is within Minerva's 0.36 m/s requirement, 0.6 m/s beyond the 0.46 m/s at
    # which strongest-current loses it
    assert q.stdout.split() == ["p_speed,status"] + ["0.2,passed"] * 2 + ["0.6,failed"] * 2
    assert (out / "report.html").is_file()


def test_the_documented_error_is_the_loaders(tmp_path: Path) -> None:
    text = example().replace("grid:\n  direction:", "grid:\n  sped:")
    path = project(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_campaign(path)
    shown = str(err.value).replace(str(path), "campaigns/current-check.yaml")
    assert shown.splitlines()[0] in DOC.read_text(encoding="utf-8")
