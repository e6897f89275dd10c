"""Benchmarks: commands that print figures (medians), never timed tests."""
