"""``weldop bench ik``: median wall time of one all-solutions IK call on the IRB 2400."""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from weldop.cell.model import RobotSpec, Tool
from weldop.kinematics import fk_tcp, ik_all, load_robot

URDF = Path(__file__).resolve().parents[2] / "cells" / "abb_irb2400" / "irb2400.urdf"


def bench_robot(urdf: Path = URDF):
    """An IRB 2400 at the world origin with a 250 mm straight tool (the sample cell's)."""
    tcp = np.eye(4)
    tcp[2, 3] = 0.25
    spec = RobotSpec("T_ROB1", urdf, "tool0", np.eye(4), Tool("tBench", tcp, 10.0, (0, 0, 0.1)),
                     np.zeros(6), np.ones(6), np.ones(6))
    return load_robot(spec)


def run(poses: int, seed: int, repeat: int) -> str:
    robot = bench_robot()
    rng = np.random.default_rng(seed)
    targets = [fk_tcp(robot, rng.uniform(robot.lower, robot.upper)) for _ in range(poses)]
    per_call, counts = [], []
    for _ in range(repeat):
        for t in targets:
            t0 = time.perf_counter()
            sols = ik_all(robot, t)
            per_call.append(time.perf_counter() - t0)
            counts.append(len(sols))
    med = statistics.median(per_call) * 1e3
    p90 = float(np.percentile(per_call, 90)) * 1e3
    return (
        f"ik_all on ABB IRB 2400, {poses} random reachable poses x {repeat} passes (seed {seed})\n"
        f"median {med:.3f} ms per pose, 90th percentile {p90:.3f} ms, "
        f"median {statistics.median(counts):.0f} solutions per pose (min {min(counts)}, max {max(counts)})"
    )
