"""The simulator qualification dossier: its checks pass on the shipped models and fail
when a model departs from its equation or its configured statistics."""

from __future__ import annotations

import re
from pathlib import Path

from hilbench.package import dossier, dossier_main


def test_the_package_dossier_passed_every_check(package) -> None:
    html = (package.out / "test-program.html").read_text(encoding="utf-8")
    passed, total = map(int, re.search(r"(\d+) of (\d+) checks passed", html).groups())
    assert passed == total >= 30 and "not applicable" not in html  # Minerva meets them all
    for group in (
        dossier.ANALYTIC,
        dossier.EQUATIONS,
        dossier.SENSORS,
        dossier.CURRENT,
        dossier.DETERMINISM,
    ):
        assert group in html


def test_a_check_whose_assumption_the_vessel_breaks_is_not_applicable_not_passed() -> None:
    # SF 30k's added mass couples surge to sway and heave: the surge balance does not hold
    checks = {c.name.split(" at ")[0]: c for c in dossier.analytic_checks("sf30k-berg")}
    surge = checks["steady surge speed"]
    assert not surge.applicable and "M couples surge" in surge.measured
    d = dossier.Dossier("sf30k-berg", "sf30k", "0", list(checks.values()))
    assert d.passed and d.applicable_count == len(checks) - 1


def test_the_model_check_names_the_term_that_departs_from_the_oracle(monkeypatch) -> None:
    from hilbench.vessel import dynamics

    real = dynamics.rk4_step

    def wrong_restoring(*args, **kwargs):  # the oracle's g(eta) 1 % off
        x, terms = real(*args, **kwargs)
        return x, {**terms, "restoring": terms["restoring"] * 1.01}

    monkeypatch.setattr(dynamics, "rk4_step", wrong_restoring)
    checks = dossier.equation_checks("minerva-kirkeby-master")
    assert [c.name for c in checks if not c.passed] == ["restoring: kernel = oracle"]


def test_a_current_with_the_wrong_std_fails_its_check(monkeypatch) -> None:
    from hilbench.environment import current

    assert all(c.passed for c in dossier.current_checks())
    real = current.exact_gauss_markov

    def noisier(mu: float, sigma: float, h: float) -> tuple[float, float]:
        phi, q = real(mu, sigma, h)
        return phi, 1.5 * q  # the process's noise gain 50 % too large

    monkeypatch.setattr(current, "exact_gauss_markov", noisier)
    failed = [c.name for c in dossier.current_checks() if not c.passed]
    assert failed == ["stationary std sigma / sqrt(2 mu)"]


def test_dossier_command_writes_the_html_and_exits_1_on_a_failed_check(
    tmp_path: Path, monkeypatch, capsys
) -> None:
    d = dossier.Dossier(vessel="v", sensors="s", hilbench_version="0")
    d.checks = [
        dossier.Check("g", "fine", "ref", "1 s", "1 s", "± 0.1 s", True),
        dossier.Check("g", "off <b>", "ref", "1 s", "2 s", "± 0.1 s", False),
    ]
    monkeypatch.setattr(dossier, "make_dossier", lambda vessel, sensors: d)
    assert dossier_main(["--out", str(tmp_path), "--no-pdf"]) == 1
    out = capsys.readouterr().out
    assert "1 of 2 applicable checks passed" in out and "FAIL g: off <b>" in out
    html = (tmp_path / "dossier.html").read_text(encoding="utf-8")
    assert "off &lt;b&gt;" in html and "CHECKS FAILED" in html
