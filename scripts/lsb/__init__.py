"""lsbench's scripts as a package: results CSVs (results), Markdown tables (tables), and the
report's analysis, verdicts, sections, README block and figures; scripts/report is its CLI."""
