"""Command line: a thin layer over the pipeline stages.

Bad input ends with one line on stderr naming the file, the key path and what was
expected, and exit status 2 (never a traceback).
"""

from __future__ import annotations

import argparse
import os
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

    from weldop.collision.arm import build_arm_collision

    cell, robots = _load(args.cell)
    arms = [build_arm_collision(cell, robot) for robot in robots]  # built once for the reach and the report
    reports = check_cell(cell, robots, arms)
    print(format_report(cell, robots, reports, arms))
    return 0 if all(r.reachable for r in reports) else 1


def _progress(quiet: bool, stages: list | None = None):
    """Progress on stderr; with ``stages`` given, also records (time, message) per stage."""
    import time

    start = time.perf_counter()

    def report(message: str) -> None:
        _raise_if_signalled()
        now = time.perf_counter() - start
        if stages is not None:
            stages.append((now, message))
        if not quiet:
            print(f"[{now:6.2f} s] {message}", file=sys.stderr, flush=True)

    return report


def _print_profile(stages: list) -> None:
    print("stage times (s):", file=sys.stderr)
    for (t0, msg), (t1, _) in zip(stages[:-1], stages[1:]):
        print(f"  {t1 - t0:7.3f}  {msg}", file=sys.stderr)
    print(f"  {stages[-1][0]:7.3f}  total", file=sys.stderr)
    from weldop.compiled import status

    print(f"kernels: {status()}", file=sys.stderr)


def cmd_plan(args: argparse.Namespace) -> int:
    from weldop.run import plan_to_folder

    stages: list = []
    plan_to_folder(args.cell, args.out, seed=args.seed, postprocessor=args.postprocessor, force=args.force,
                   pictures=not args.no_report, progress=_progress(args.quiet, stages), note=_note,
                   before_replace=_raise_if_signalled)
    if args.profile:
        _print_profile(stages)
    return 0


def _note(message: str) -> None:
    print(f"weldop: note: {message}", file=sys.stderr)


def cmd_plan_many(args: argparse.Namespace) -> int:
    from weldop.batch import SUMMARY, plan_many

    if args.jobs is not None and args.jobs < 1:
        raise InputError("--jobs", "--jobs", f"expected at least 1 worker, got {args.jobs}")
    report = None if args.quiet else (lambda message: print(f"weldop: {message}", file=sys.stderr, flush=True))
    outcomes = plan_many(args.cells, args.out, seeds=args.seeds, best=args.best, scheduler=args.scheduler,
                         workers=args.jobs, postprocessor=args.postprocessor, pictures=not args.no_report,
                         force=args.force, engine=args.engine, progress=report)
    failed = [o for o in outcomes if o.status != "planned"]
    if not args.quiet:
        print(f"weldop: {len(outcomes) - len(failed)} planned, {len(failed)} failed: {args.out}/{SUMMARY}",
              file=sys.stderr)
    return 2 if failed else 0


def cmd_diff(args: argparse.Namespace) -> int:
    from weldop.diff import diff_outputs, format_diff

    for name in ("tol_mm", "tol_deg", "tol_s"):
        value = getattr(args, name)
        if not (value >= 0.0 and value != float("inf")):
            raise InputError(f"--{name.replace('_', '-')}", "", f"expected a finite tolerance >= 0, got {value}")
    try:
        changes = diff_outputs(args.old, args.new, tol_mm=args.tol_mm, tol_deg=args.tol_deg, tol_s=args.tol_s,
                               full=args.full)
    except (ValueError, TypeError, IndexError, KeyError, AttributeError) as exc:  # data of an unexpected shape
        raise InputError(f"{args.old} / {args.new}", "", f"expected two weldop plan output folders; found data of "
                         f"another shape ({type(exc).__name__}: {exc})") from None
    print(format_diff(args.old, args.new, changes))
    return 1 if changes else 0


def cmd_bench_ik(args: argparse.Namespace) -> int:
    from weldop.bench.ik import run

    print(run(args.poses, args.seed, args.repeat))
    return 0


def cmd_bench_tsp(args: argparse.Namespace) -> int:
    from weldop.bench import DEFAULT_INSTANCES
    from weldop.bench.tsp import run

    instances = args.instances if args.instances is not None else [] if args.random else list(DEFAULT_INSTANCES)
    print(run(instances, args.algorithms.split(","), args.runs, args.pop, args.iters, args.seed,
              args.optimum, args.json, args.plot, _progress(args.quiet), args.random or []))
    return 0


def cmd_bench_cells(args: argparse.Namespace) -> int:
    from weldop.bench.cells import run_quality, run_scaling

    if args.quality:
        print(run_quality(args.joints, args.samples, args.seed))
    else:
        print(run_scaling(args.joints, args.seed, _progress(args.quiet)))
    return 0


def cmd_import_spots(args: argparse.Namespace) -> int:
    """The list's joints as the cell file's ``weld_joints:`` section, on stdout."""
    from pathlib import Path

    from weldop.cell.load import list_joints
    from weldop.units import fixed

    cell, _ = _load(args.cell)
    path = Path(args.list)
    if not path.is_file():
        raise InputError(str(path), "", "expected a weld-point list file (not found)")
    joints = list_joints(path, args.frame, cell.workpiece)
    lines = [f"# weld_joints of {path.name} (workpiece frame, mm), for {args.cell}",
             "weld_joints:"]
    for j in joints:
        pos = ", ".join(fixed(v * 1000.0, 3) for v in j.position)
        nrm = ", ".join(fixed(v, 6) for v in j.normal)
        note = "  # " + "; ".join(x for x in (j.label and f"name {j.label}",
                                              j.normal_from_mesh and "normal from the part mesh: check its side")
                                  if x) if (j.label or j.normal_from_mesh) else ""
        lines.append(f"  - {{id: {j.id}, position_mm: [{pos}], normal: [{nrm}], pose: {j.pose}, "
                     f"weld_time_s: {j.weld_time_s:g}}}{note}")
    print("\n".join(lines))
    return 0


def cmd_bench_cycle(args: argparse.Namespace) -> int:
    from weldop.bench.cycle import run

    print(run(args.cells))
    return 0


def cmd_bench_mesh(args: argparse.Namespace) -> int:
    from weldop.bench.mesh import run

    print(run(args.cell, args.splits, _progress(args.quiet)))
    return 0


def cmd_schema(args: argparse.Namespace) -> int:
    import json

    from weldop.cell.schema import cell_schema

    print(json.dumps(cell_schema(), indent=2))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="weldop", description="Offline programming of dual-robot welding cells.")
    parser.add_argument("--version", action="version", version=f"weldop {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("check", help="report, for every weld joint, whether and how each robot reaches it")
    p.add_argument("cell", help="cell file (YAML)")
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("plan", help="plan the cell and write the robot programs, CSV reports and plan.json")
    p.add_argument("cell", help="cell file (YAML)")
    p.add_argument("--out", required=True, help="output folder (written to a temporary folder, then moved in place)")
    p.add_argument("--seed", type=int, default=None, help="random seed (default: the cell's seed)")
    p.add_argument("--force", action="store_true", help="replace an existing output folder")
    p.add_argument("--postprocessor", default=None, help="post-processor name (default: the cell's, abb_rapid)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--no-report", action="store_true", help="skip the pictures in DIR/report/")
    p.add_argument("--profile", action="store_true", help="print the time of each stage on stderr")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("plan-many", help="plan several cells or seeds side by side (Dask or a local pool)")
    p.add_argument("cells", nargs="+", help="cell files (YAML)")
    p.add_argument("--out", required=True, help="output folder: OUT/<cell>/ (or OUT/<cell>/seed_<k>/) and summary.csv")
    p.add_argument("--seeds", default=None, help="seeds per cell, e.g. 1-8 or 1,3,5 (default: each cell's own)")
    p.add_argument("--best", action="store_true", help="keep only the best seed's output per cell (by makespan)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://host:8786 (default: a "
                   "local cluster)")
    p.add_argument("--jobs", type=int, default=None, help="local workers (default: one per core)")
    p.add_argument("--engine", choices=("auto", "dask", "local"), default="auto",
                   help="Dask distributed, or a local process pool (auto: Dask if installed)")
    p.add_argument("--force", action="store_true", help="replace existing output folders")
    p.add_argument("--postprocessor", default=None, help="post-processor name (default: each cell's)")
    p.add_argument("--no-report", action="store_true", help="skip the pictures in each report/")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=cmd_plan_many)

    p = sub.add_parser("diff", help="what changed between two output folders of weldop plan")
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--tol-mm", type=float, default=0.01, help="target position tolerance (mm)")
    p.add_argument("--tol-deg", type=float, default=0.01, help="target orientation and joint tolerance (deg)")
    p.add_argument("--tol-s", type=float, default=0.001, help="cycle time tolerance (s)")
    p.add_argument("--full", action="store_true", help="every changed statement line, not the first 12")
    p.set_defaults(func=cmd_diff)

    p = sub.add_parser("import-spots", help="a weld-point list (CSV / tab-separated) as the cell file's weld_joints")
    p.add_argument("list", help="the list file (columns: see docs/cell-file.md)")
    p.add_argument("--cell", required=True, help="the cell whose part the list is for (normals, frame)")
    p.add_argument("--frame", choices=("workpiece", "world"), default="workpiece",
                   help="the frame of the list's coordinates")
    p.set_defaults(func=cmd_import_spots)

    p = sub.add_parser("schema", help="the cell file's JSON Schema on stdout, for editors (docs/cell-file.md)")
    p.set_defaults(func=cmd_schema)

    bench = sub.add_parser("bench", help="benchmarks that print figures")
    bsub = bench.add_subparsers(dest="bench", required=True)
    b = bsub.add_parser("ik", help="median time of an all-solutions IK call on an IRB 2400")
    b.add_argument("--poses", type=int, default=1000, help="random reachable poses")
    b.add_argument("--repeat", type=int, default=5, help="timed passes over the poses")
    b.add_argument("--seed", type=int, default=1)
    b.set_defaults(func=cmd_bench_ik)
    from weldop.bench import DEFAULT_INSTANCES

    b = bsub.add_parser("tsp", help="the paper's sequencer comparison on TSPLIB instances, and on random ones")
    b.add_argument("--instances", nargs="+", default=None,
                   help="TSPLIB files, or names of the bundled ones (default: " + ", ".join(DEFAULT_INSTANCES)
                        + ", or none with --random; pr1002 is bundled too)")
    b.add_argument("--random", type=int, nargs="+", default=None, metavar="N",
                   help="also random uniform instances of N nodes (from --seed), measured against their "
                        "Held-Karp lower bound (and rand1000-s1 against its bundled best-known tour too)")
    b.add_argument("--algorithms", default="gcpso,gcpso-ls,pso,ga,gpso,cpso", help="comma-separated")
    b.add_argument("--runs", type=int, default=30)
    b.add_argument("--pop", type=int, default=100)
    b.add_argument("--iters", type=int, default=500)
    b.add_argument("--seed", type=int, default=1, help="run r uses seed + r")
    b.add_argument("--optimum", type=float, default=None, help="optimum length (default: from the file's comment)")
    b.add_argument("--json", default=None, help="write every run's record and convergence curve here")
    b.add_argument("--plot", default=None, help="PNG of the mean convergence curves (needs matplotlib)")
    b.add_argument("--quiet", action="store_true")
    b.set_defaults(func=cmd_bench_tsp)
    b = bsub.add_parser("cells", help="synthetic cells: planner scaling, or quality against the exact optimum")
    b.add_argument("--joints", type=int, nargs="+", default=[60, 120, 240])
    b.add_argument("--seed", type=int, default=1)
    b.add_argument("--quality", action="store_true", help="compare with the exact two-robot min-max (<= 14 joints)")
    b.add_argument("--samples", type=int, default=5, help="cells per size for --quality")
    b.add_argument("--quiet", action="store_true")
    b.set_defaults(func=cmd_bench_cells)
    b = bsub.add_parser("cycle", help="each robot's planned cycle against the jerk-limited bound of its weld order")
    b.add_argument("cells", nargs="*", default=["cells/whitebody_dual_irb2400/cell.yaml"], help="cell files")
    b.set_defaults(func=cmd_bench_cycle)
    b = bsub.add_parser("mesh", help="a cell planned with its part's mesh split finer (the same surface), as a "
                                     "user's STL is")
    b.add_argument("cell", nargs="?", default="cells/whitebody_dual_irb2400/cell.yaml", help="cell file")
    b.add_argument("--splits", type=int, nargs="+", default=[0, 2, 4],
                   help="k per plan: each triangle split into 4^k (0: the mesh as given)")
    b.add_argument("--quiet", action="store_true")
    b.set_defaults(func=cmd_bench_mesh)
    return parser


class Terminated(BaseException):
    """SIGTERM, turned into an exception so that the staged output is removed."""


_SIGNALLED: list = []  # non-empty once SIGTERM arrived


def _terminate(signum, frame):
    _SIGNALLED.append(signum)
    raise Terminated()


def _raise_if_signalled() -> None:
    """A SIGTERM whose exception was swallowed (raised inside an at-fork hook or a
    destructor, where Python only prints it) ends the run at the next stage."""
    if _SIGNALLED:
        raise Terminated()


def main(argv: list[str] | None = None) -> int:
    import signal

    parser = build_parser()
    args = parser.parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        return int(args.func(args))
    except InputError as exc:
        print(f"weldop: error: {exc}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:
        if exc.name not in ("pinocchio", "coal"):
            raise
        print(f"weldop: error: the {exc.name} package is not installed: pip installs it with weldop on Linux and "
              "macOS; on Windows install it from conda-forge first (docs/windows.md)", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `weldop diff A B | head`
        sys.stdout = open(os.devnull, "w")
        return 0
    except (KeyboardInterrupt, Terminated, SystemError) as exc:
        # a signal that lands inside compiled (numba) code arrives wrapped in a SystemError
        stop = (exc.__cause__ or exc.__context__) if isinstance(exc, SystemError) else exc
        if isinstance(stop, Terminated):
            print("weldop: terminated", file=sys.stderr)
            return 143
        if isinstance(stop, KeyboardInterrupt):
            print("weldop: interrupted", file=sys.stderr)
            return 130
        raise
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
