"""lsbench's report-side tools as a package, run as `python3 scripts/lsb CMD` (cli.py lists the
commands): results CSVs (results), Markdown tables (tables), the report's analysis, verdicts,
sections, README block and figures (report), the performance targets (perf), the CI gate (gate),
the repository checks (checks/) and the paper's tables (data/)."""
