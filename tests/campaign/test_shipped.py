"""The shipped campaigns validate, sample by sample; the Minerva envelope agrees with
testcases/performance/strongest-current.yaml where both measure the limit."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from hilbench.campaign.run import Plan
from hilbench.campaign.space import points, template_doc
from hilbench.campaign.spec import load_campaign
from tests.campaign.conftest import ROOT

SHIPPED = sorted((ROOT / "campaigns").glob("*.yaml"))


def test_campaigns_are_shipped() -> None:
    names = {p.stem for p in SHIPPED}
    assert {"minerva-envelope", "sf30k-envelope", "minerva-uncertainty"} <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_campaign_validates_at_every_point(path: Path) -> None:
    c = load_campaign(path)
    plan = Plan(c, template_doc(c), points(c))
    plan.check()  # every point, and every search's bracket ends, as a test case
    if c.search is not None:  # the envelopes: 36 directions, intact and each thruster lost
        assert len(plan.points) == 36 * len(c.grid["failure"])  # type: ignore[arg-type]


# strongest-current (seed 6, the same template physics: constant current from t = 0, lost
# at 2 m) held 0.36 m/s and lost the vehicle at the 0.46 m/s step, at 0 and at 90 deg: its
# limit lies in [0.36, 0.46). The envelope's bisection limit must lie in that bracket
# widened by the search's tolerance. The envelope takes minutes: point this test at a
# finished run with HILBENCH_ENVELOPE_DIR=reports/campaign-minerva-envelope.
STRONGEST_HELD, STRONGEST_LOST = 0.36, 0.46


@pytest.mark.skipif(
    not os.environ.get("HILBENCH_ENVELOPE_DIR"), reason="no envelope run: HILBENCH_ENVELOPE_DIR"
)
def test_minerva_envelope_agrees_with_strongest_current() -> None:
    pytest.importorskip("duckdb", reason="the campaign extra: pip install hilbench[campaign]")
    from hilbench.campaign.store import query

    out = Path(os.environ["HILBENCH_ENVELOPE_DIR"])
    tol = load_campaign(ROOT / "campaigns" / "minerva-envelope.yaml").search.tolerance  # type: ignore[union-attr]
    got = query(
        out,
        "SELECT p_direction, \"limit\" FROM limits WHERE p_failure = 'none' "
        "AND p_direction IN (0, 90) ORDER BY 1",
    )
    assert list(got.p_direction) == [0, 90]
    for limit in got["limit"]:
        assert STRONGEST_HELD - tol <= limit < STRONGEST_LOST + tol
