"""The campaign's points and samples.

A point is one assignment of the grid's and the random draws' parameters; a sample is a
point (plus the searched parameter's value, for a probe) applied to the template: a fully
resolved test case. A sample is addressed by its content, the SHA-256 of the resolved test
case with its seed: the same sample is the same key in every run of every campaign, so a
resumed campaign knows what it has already, and two campaigns sharing samples agree.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from hilbench.campaign.paths import PathError, fill, parse_path, set_path
from hilbench.campaign.spec import Campaign, Distribution, Range
from hilbench.project import case_defaults
from hilbench.scenario.checks import check_case
from hilbench.scenario.errors import problems_from_validation
from hilbench.scenario.merge import project_root, resolve_extends
from hilbench.scenario.sources import Doc
from hilbench.scenario.testcase import TestCase
from hilbench.yamlload import InputError, Problem


@dataclass
class Sample:
    key: str  # content address: sha256 hex of the resolved test case and its seed
    values: dict[str, Any]  # parameter -> value, as set
    data: dict[str, Any]  # the resolved test case (plain data)
    source: str  # the template's file
    case_id: str
    group: int | None = None  # the search this sample probes for (None: a fixed sample)
    point: int = 0  # index of the point in the campaign's space
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def seed(self) -> int:
        return int(self.data.get("seed", 0))

    def payload(self, timeout: float) -> dict[str, Any]:
        """What a worker needs, as plain data (a Dask worker may be another machine)."""
        return {
            "key": self.key,
            "case_id": self.case_id,
            "data": self.data,
            "source": self.source,
            "values": self.values,
            "timeout": timeout,
        }


def template_doc(campaign: Campaign) -> Doc:
    """The template test case as the loader sees it: `extends:` merged, the project's
    control: and link: defaults under it. A template is one test item: no matrix."""
    path = campaign.template_path
    doc = resolve_extends(path, root=project_root(path))
    if not isinstance(doc.data, dict):
        raise InputError([doc.problem((), "a test case is a mapping")])
    if "matrix" in doc.data:
        message = "a campaign's template is one item; its parameters replace the matrix"
        raise InputError([doc.problem(("matrix",), message), campaign.problem(("template",), "")])
    doc.data = {**case_defaults(path), **doc.data}
    return doc


def axis_values(axis: Any) -> list[Any]:
    return axis.values() if isinstance(axis, Range) else list(axis)


def _draw(d: Distribution, rng: np.random.Generator, n: int) -> list[Any]:
    if d.uniform is not None:
        return [float(x) for x in rng.uniform(d.uniform[0], d.uniform[1], n)]
    if d.normal is not None:
        return [float(x) for x in rng.normal(d.normal[0], d.normal[1], n)]
    if d.integers is not None:
        return [int(x) for x in rng.integers(d.integers[0], d.integers[1], n, endpoint=True)]
    assert d.choice is not None
    return [d.choice[int(i)] for i in rng.integers(0, len(d.choice), n)]


def random_points(campaign: Campaign) -> list[dict[str, Any]]:
    """The Latin hypercube's and the Monte Carlo's samples (their product when both are
    given), drawn from generators seeded by the campaign's seed: the same file gives the
    same samples."""
    sets: list[list[dict[str, Any]]] = []
    if campaign.latin_hypercube is not None:
        from scipy.stats import qmc

        lhs = campaign.latin_hypercube
        names = list(lhs.ranges)
        unit = qmc.LatinHypercube(d=len(names), seed=np.random.default_rng(campaign.seed))
        lows = [lhs.ranges[n][0] for n in names]
        highs = [lhs.ranges[n][1] for n in names]
        scaled = qmc.scale(unit.random(lhs.samples), lows, highs) if lows != highs else None
        rows = []
        for i in range(lhs.samples):
            row: dict[str, Any] = {}
            for j, n in enumerate(names):
                x = float(scaled[i, j]) if scaled is not None else float(lows[j])
                row[n] = int(np.floor(x)) if n in lhs.integer else x
            rows.append(row)
        sets.append(rows)
    if campaign.monte_carlo is not None:
        mc = campaign.monte_carlo
        # one generator per parameter (seeded from the campaign's seed and the name), so
        # adding a parameter does not change the others' draws
        columns = {
            n: _draw(d, np.random.default_rng([campaign.seed, *n.encode()]), mc.samples)
            for n, d in mc.draws.items()
        }
        sets.append([{n: columns[n][i] for n in columns} for i in range(mc.samples)])
    out: list[dict[str, Any]] = [{}]
    for rows in sets:
        out = [{**a, **b} for a in out for b in rows]
    return out


def points(campaign: Campaign) -> list[dict[str, Any]]:
    """Grid (in the file's order of axes, the last varying fastest) x random draws."""
    names = list(campaign.grid)
    grid = [
        dict(zip(names, combo, strict=True))
        for combo in itertools.product(*(axis_values(campaign.grid[n]) for n in names))
    ]
    draws = random_points(campaign)
    return [{**g, **d} for g in grid for d in draws]


def apply(campaign: Campaign, data: dict[str, Any], values: dict[str, Any]) -> dict[str, Any]:
    """The template's data with every parameter's value set at its paths."""
    out = copy.deepcopy(data)
    for name, value in values.items():
        for target in campaign.parameters[name].targets():
            v = value
            if target.scale is not None and isinstance(v, int | float) and v is not True:
                v = float(v) * target.scale
            if target.templated:
                v = None if value is None else fill(target.value, value)
            try:
                set_path(out, parse_path(target.path), v)
            except PathError as exc:
                raise InputError(
                    [campaign.problem(("parameters", name, "set"), str(exc))]
                ) from None
    return out


def _canonical(node: Any) -> Any:
    """90.0 and 90 are one value to the schema (a float field takes both): one in the key."""
    if isinstance(node, dict):
        return {k: _canonical(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_canonical(v) for v in node]
    if isinstance(node, float) and node.is_integer():
        return int(node)
    return node


def content_key(data: dict[str, Any]) -> str:
    """SHA-256 of the resolved test case and its seed; the id and title, which name the
    sample rather than say what it is, are left out."""
    body = _canonical({k: v for k, v in data.items() if k not in ("id", "title")})
    text = json.dumps({"case": body, "seed": data.get("seed", 0)}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def make_sample(
    campaign: Campaign, template: Doc, values: dict[str, Any], point: int, group: int | None
) -> Sample:
    data = apply(campaign, template.data, values)
    data.pop("id", None)
    key = content_key(data)
    case_id = f"{campaign.id}[{key[:16]}]"
    data["id"] = case_id
    return Sample(key, dict(values), data, str(campaign.template_path), case_id, group, point)


def validate_sample(campaign: Campaign, template: Doc, sample: Sample) -> TestCase:
    """The sample as a validated test case (the loader's model and cross-field checks);
    its problems are located in the template and named by the campaign's parameters."""
    doc = Doc(sample.data, template.marks, template.key_marks, template.file)
    problems: list[Problem] = []
    try:
        case = TestCase.model_validate(sample.data)
    except ValidationError as exc:
        problems = problems_from_validation(exc, doc, TestCase)
        case = None
    if case is not None:
        finish(case, sample)
        case._doc = doc
        problems = check_case(case)
    if problems:
        given = ", ".join(f"{k}={label(v)}" for k, v in sample.values.items())
        located = [Problem(p.file, p.mark, p.path, f"{p.message} (with {given})") for p in problems]
        raise InputError([*located, campaign.problem(("parameters",), "sets the values above")])
    assert case is not None
    return case


def finish(case: TestCase, sample: Sample) -> None:
    case.id = sample.case_id
    case._source = sample.source
    case._parameters = dict(sample.values)


def case_of(payload: dict[str, Any]) -> TestCase:
    """A worker's test case from a payload (validated already by the campaign)."""
    case = TestCase.model_validate(payload["data"])
    case.id = payload["case_id"]
    case._source = str(Path(payload["source"]))
    case._parameters = dict(payload["values"])
    case._doc = Doc(payload["data"], file=payload["source"])
    return case


def label(value: Any) -> str:
    """A parameter value as the results and the report show it."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, dict | list):
        return json.dumps(value, sort_keys=True)
    return str(value)
