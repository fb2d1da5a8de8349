"""Campaigns: one test case as a template, a parameter space over it, thousands of samples.

spec.py       the campaign file (campaigns/*.yaml), validated with file:line errors
paths.py      dotted paths into a test case's data (environment.current.speed, events[0]...)
space.py      grids, Latin hypercube and Monte Carlo points; samples, content-addressed
search.py     bisection per grid point: the largest value for which the criteria pass
worker.py     one sample run in-process (hilbench.runner.execute) -> a result row
executors.py  local worker processes (forked, killed ones retried) and Dask distributed
store.py      the results store: rows.jsonl (durable journal), samples.parquet, kept logs
stats.py      pass probability with Wilson / Clopper-Pearson bounds, sensitivity
report.py     the campaign's self-contained HTML report (polar capability plot...)
run.py        `hilbench campaign FILE`, `hilbench campaign query DIR SQL`
"""
