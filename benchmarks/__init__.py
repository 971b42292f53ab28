"""Timing benchmarks (run as ``python -m benchmarks.<name>``); never imported by the tests."""
