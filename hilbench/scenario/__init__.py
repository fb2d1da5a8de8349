"""YAML test cases: schema, line-numbered loading, events, the acceptance-criteria language.

cases = load_testcases("testcases/fmea/")          # InputError lists every problem
results = evaluate_criteria(case, log, events)     # list[CriterionResult]
cond = parse_expression(case.events[0].when)       # cond.evaluate_row(values, t)
"""

from hilbench.scenario.checks import validate_signals
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.events import Event
from hilbench.scenario.expression import Expression, ExpressionError, parse_expression
from hilbench.scenario.jsonschema import testcase_json_schema
from hilbench.scenario.loader import is_testcase_file, load_testcases, validate_paths
from hilbench.scenario.testcase import TestCase
from hilbench.scenario.verdict import evaluate_criteria, evaluate_criterion

__all__ = [
    "Criterion",
    "Event",
    "Expression",
    "ExpressionError",
    "TestCase",
    "evaluate_criteria",
    "evaluate_criterion",
    "is_testcase_file",
    "load_testcases",
    "parse_expression",
    "testcase_json_schema",
    "validate_paths",
    "validate_signals",
]
