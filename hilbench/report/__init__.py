"""FAT-style HTML reports, plots and run comparison, made from run records and logs only."""

from hilbench.report.compare import Comparison, compare_main, compare_runs
from hilbench.report.external import ExternalComparison, compare_external, compare_external_main
from hilbench.report.report import report_main, write_report

__all__ = [
    "Comparison",
    "ExternalComparison",
    "compare_external",
    "compare_external_main",
    "compare_main",
    "compare_runs",
    "report_main",
    "write_report",
]
