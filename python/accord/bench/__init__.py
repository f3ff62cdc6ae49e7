"""Benchmarks that reproduce the papers' tables (run each module with ``python -m``)."""
