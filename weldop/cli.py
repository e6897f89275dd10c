"""Command line: a thin layer over the pipeline stages.

Bad input ends with one line on stderr naming the file, the key path and what was
expected, and exit status 2 (never a traceback).
"""

from __future__ import annotations

import argparse
import sys

from weldop import __version__
from weldop.errors import InputError


def _load(path: str):
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot

    cell = load_cell(path)
    return cell, [load_robot(spec) for spec in cell.robots]


def cmd_check(args: argparse.Namespace) -> int:
    from weldop.check import check_cell, format_report

    cell, robots = _load(args.cell)
    reports = check_cell(cell, robots)
    print(format_report(cell, reports))
    return 0 if all(r.reachable for r in reports) else 1


def cmd_bench_ik(args: argparse.Namespace) -> int:
    from weldop.bench.ik import run

    print(run(args.poses, args.seed, args.repeat))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="weldop", description="Offline programming of dual-robot welding cells.")
    parser.add_argument("--version", action="version", version=f"weldop {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("check", help="report, for every weld joint, whether and how each robot reaches it")
    p.add_argument("cell", help="cell file (YAML)")
    p.set_defaults(func=cmd_check)

    bench = sub.add_parser("bench", help="benchmarks that print figures")
    bsub = bench.add_subparsers(dest="bench", required=True)
    b = bsub.add_parser("ik", help="median time of an all-solutions IK call on an IRB 2400")
    b.add_argument("--poses", type=int, default=1000, help="random reachable poses")
    b.add_argument("--repeat", type=int, default=5, help="timed passes over the poses")
    b.add_argument("--seed", type=int, default=1)
    b.set_defaults(func=cmd_bench_ik)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except InputError as exc:
        print(f"weldop: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("weldop: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
