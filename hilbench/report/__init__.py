"""FAT-style HTML reports, plots and run comparison, made from run records and logs only."""

from hilbench.report.report import report_main, write_report

__all__ = ["report_main", "write_report"]
