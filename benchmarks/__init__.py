"""`offboard bench` / `python -m benchmarks`: speed and scale figures (issue 6, docs/BENCHMARKS.md)."""
