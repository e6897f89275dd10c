"""Benchmarks: commands that print figures (medians), never timed tests."""

PAPER_INSTANCES = ("eil51", "berlin52", "st70", "eil76")  # the paper's TSPLIB comparison
DEFAULT_INSTANCES = PAPER_INSTANCES + ("kroA100",)  # here, not in tsp.py: the CLI's parser needs no numba
