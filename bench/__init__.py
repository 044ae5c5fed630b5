"""Benchmarks and experiments: ``python -m bench.NAME`` from a checkout; installed too, for their console scripts."""
