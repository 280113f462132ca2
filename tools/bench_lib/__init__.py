"""tools/bench's measurements (tools/bench.md): one module per part, run by tools/bench_run.py. What
is not bench-specific (YAML text edits, starting and stopping the cell, reading run files) is
tools/harness."""
