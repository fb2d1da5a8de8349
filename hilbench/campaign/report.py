"""The campaign report: one self-contained HTML page made from the results store only
(manifest.json, samples/, limits.parquet); it never runs a sample.

    DP capability plot   limiting value of the searched parameter (the current's speed) per
                         direction, one curve per other grid value (intact, each single
                         thruster failure), the worst failure drawn heavy in red
                         (DNV-ST-0111's capability plot, level 3: time-domain simulation)
    pass probability     per criterion: passes / samples, Wilson and Clopper-Pearson 95 %
    sensitivity          Spearman's rank correlation of each criterion with each parameter
    worst samples        the N worst per criterion, with their kept logs
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import jinja2
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
from markupsafe import Markup

from hilbench.campaign.stats import clopper_pearson, spearman, wilson
from hilbench.campaign.store import LIMITS, SAMPLES, read_manifest
from hilbench.report.templating import TEMPLATES as REPORT_TEMPLATES
from hilbench.report.templating import make_environment

HERE = Path(__file__).parent / "templates"
INTACT = "none"  # the label of a grid value null: no failure appended
WORST_SHOWN = 10


def _environment() -> jinja2.Environment:
    return make_environment(HERE, REPORT_TEMPLATES)  # every string may come from a campaign


def _samples(out: Path) -> pd.DataFrame:
    parts = sorted((out / SAMPLES).glob("*.parquet"))
    if not parts:
        raise ValueError(f"{out}: no campaign results (samples/*.parquet)")
    return pd.concat([pq.read_table(p).to_pandas() for p in parts], ignore_index=True)


def capability(limits: pd.DataFrame, manifest: dict[str, Any]) -> list[dict[str, Any]]:
    """One curve per value of the grid's other axes: [(direction deg, limit)], sorted."""
    angle = manifest.get("angle")
    if angle is None or f"p_{angle}" not in limits:
        return []
    others = [f"p_{g}" for g in manifest["grid"] if g != angle and f"p_{g}" in limits]
    groups = limits.groupby(others, sort=False) if others else [((), limits)]
    curves = []
    for key, frame in groups:
        key = key if isinstance(key, tuple) else (key,)
        label = ", ".join(f"{o[2:]}={k}" for o, k in zip(others, key, strict=True)) or "all"
        intact = bool(others) and all(str(k) == INTACT for k in key)
        frame = frame.sort_values(f"p_{angle}")
        lim = frame["limit"].astype("float64").fillna(0.0).to_numpy()
        curves.append(
            {
                "label": ("intact" if intact else label),
                "intact": intact,
                "worst": False,
                "direction": frame[f"p_{angle}"].astype("float64").to_numpy(),
                "limit": lim,
                "min": float(lim.min()) if len(lim) else math.nan,
                "area": float(np.mean(lim**2)) if len(lim) else math.nan,
                "rows": list(frame.to_dict("records")),
            }
        )
    failures = [c for c in curves if not c["intact"]]
    if len(curves) > 1 and failures:
        worst = min(failures, key=lambda c: (c["area"], c["min"]))
        worst["worst"] = True
    return curves


def _round(directions: np.ndarray) -> bool:
    """Directions all around the circle: the gap from the last back to the first is no
    wider than the widest gap between neighbours."""
    d = np.sort(np.mod(directions, 360.0))
    if len(d) < 3:
        return False
    return bool(d[0] + 360.0 - d[-1] <= np.max(np.diff(d)) + 1e-9)


def polar_svg(curves: list[dict[str, Any]], unit: str, title: str) -> Markup:
    """The capability plot as an inline vector figure (the run report's style and size)."""
    from matplotlib.figure import Figure

    from hilbench.report.canvas import Plot, to_svg

    fig = Figure(figsize=(6.4, 6.0))
    ax: Any = fig.add_subplot(projection="polar")  # PolarAxes
    ax.set_theta_zero_location("N")  # north up, clockwise: the current's direction (NED)
    ax.set_theta_direction(-1)
    for c in curves:
        theta, r = np.radians(c["direction"]), c["limit"]
        if _round(c["direction"]):  # the curve closes only over the whole circle
            theta, r = np.append(theta, theta[:1]), np.append(r, r[:1])
        if c.get("worst"):
            ax.plot(theta, r, "o-", color="#c0392b", lw=2.8, ms=3, label=f"{c['label']} (worst)")
        elif c["intact"]:
            ax.plot(theta, r, "o-", color="#1b1b1b", lw=2.2, ms=3, label=c["label"])
        else:
            ax.plot(theta, r, "o-", lw=1.0, ms=2, alpha=0.8, label=c["label"])
    ax.set_rlim(0, None)
    ax.set_title(title, fontsize=10)
    ax.set_rlabel_position(112.5)
    ax.text(math.radians(112.5), ax.get_rmax() * 1.1, unit, fontsize=8, ha="center", color="#444")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    fig.subplots_adjust(left=0.06, right=0.68, top=0.9, bottom=0.06)
    return Plot(title, to_svg(fig)).inline("capability")


def pass_rates(samples: pd.DataFrame, manifest: dict[str, Any]) -> list[dict[str, Any]]:
    judged = samples[samples.status.isin(["passed", "failed"])]
    out = []
    for name, s in manifest["criteria"].items():
        col = f"c_{s}_verdict"
        if col not in judged:
            continue
        verdicts = judged[col].dropna()
        n = len(verdicts)
        k = int((verdicts == "pass").sum())
        out.append(
            {
                "name": name,
                "n": n,
                "k": k,
                "p": (k / n) if n else None,
                "wilson": wilson(k, n),
                "clopper_pearson": clopper_pearson(k, n),
            }
        )
    n = len(judged)
    k = int((judged.status == "passed").sum())
    out.append(
        {
            "name": "all criteria (the sample passed)",
            "n": n,
            "k": k,
            "p": (k / n) if n else None,
            "wilson": wilson(k, n),
            "clopper_pearson": clopper_pearson(k, n),
        }
    )
    return out


def sensitivity(samples: pd.DataFrame, manifest: dict[str, Any]) -> dict[str, Any]:
    params = [
        p
        for p in manifest["parameters"]
        if f"p_{p}" in samples and pd.api.types.is_numeric_dtype(samples[f"p_{p}"])
    ]
    rows = []
    for name, s in manifest["criteria"].items():
        col = f"c_{s}_measured"
        if col not in samples:
            continue
        y = samples[col].astype("float64").to_numpy()
        rows.append(
            {
                "name": name,
                "rho": [
                    spearman(samples[f"p_{p}"].astype("float64").to_numpy(), y) for p in params
                ],
            }
        )
    return {"parameters": params, "rows": rows}


def _floats(column: pd.Series) -> np.ndarray:
    return np.asarray(column.astype("float64").to_numpy())


def worst(samples: pd.DataFrame, manifest: dict[str, Any]) -> list[dict[str, Any]]:
    params = [f"p_{p}" for p in manifest["parameters"] if f"p_{p}" in samples]
    out = []
    for name, s in manifest["criteria"].items():
        col = f"c_{s}_margin"
        if col not in samples:
            continue
        ranked = samples[samples[col].notna()].sort_values(col).head(WORST_SHOWN)
        out.append(
            {
                "name": name,
                "params": [p[2:] for p in params],
                "rows": [
                    {
                        "key": r["key"][:16],
                        "values": [r[p] for p in params],
                        "measured": r.get(f"c_{s}_measured"),
                        "limit": r.get(f"c_{s}_limit"),
                        "margin": r[col],
                        "status": r["status"],
                        "log": r.get("log_file"),
                    }
                    for r in ranked.to_dict("records")
                ],
            }
        )
    return out


def _fmt(v: Any, digits: int = 4) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def write_report(out: Path) -> Path:
    manifest = read_manifest(out)
    samples = _samples(out)
    limits = pq.read_table(out / LIMITS).to_pandas() if (out / LIMITS).is_file() else None
    curves = capability(limits, manifest) if limits is not None else []
    search = manifest.get("search") or {}
    unit = manifest["parameters"].get(search.get("parameter", ""), {}).get("unit", "")
    polar = (
        polar_svg(curves, unit, f"limiting {search.get('parameter')} ({unit}) per direction")
        if curves
        else None
    )
    statuses = samples.status.value_counts().to_dict()
    html = (
        _environment()
        .get_template("campaign.html")
        .render(
            m=manifest,
            n=len(samples),
            statuses=statuses,
            retried=int((samples.get("attempts", pd.Series(dtype=int)) > 1).sum()),
            wall=float(samples.wall_time.sum()),
            sim=float(samples.sim_time.sum()),
            curves=curves,
            polar=polar,
            unit=unit,
            search=search,
            angle=manifest.get("angle"),
            rates=pass_rates(samples, manifest),
            sens=sensitivity(samples, manifest),
            worst=worst(samples, manifest),
            fmt=_fmt,
        )
    )
    path = out / "report.html"
    tmp = out / ".report.html.tmp"
    tmp.write_text(html, encoding="utf-8")
    tmp.replace(path)
    return path
