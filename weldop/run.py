"""One cell planned into one output folder: what ``weldop plan`` does, shared with
``weldop plan-many``'s tasks (which run it in worker processes)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from weldop.errors import InputError, PlanningError


def _quiet(message: str) -> None:
    pass


def plan_to_folder(cell_file: str | Path, out_dir: str | Path, *, seed: int | None = None,
                   postprocessor: str | None = None, force: bool = False, pictures: bool = True,
                   progress: Callable[[str], None] = _quiet, note: Callable[[str], None] = _quiet,
                   before_replace: Callable[[], None] | None = None):
    """Plan ``cell_file`` and write the programs, reports and (``pictures``) the report
    pictures to ``out_dir``: staged in a temporary folder and moved into place when
    complete; an existing ``out_dir`` only with ``force``. Returns the Plan."""
    import postprocessors
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.output import check_inputs, check_target, recover_leftovers, staged_output
    from weldop.plan.pipeline import plan_cell
    from weldop.report import write_reports

    out_dir = Path(out_dir)
    if seed is not None and seed < 0:
        raise InputError("--seed", "--seed", f"expected a non-negative integer, got {seed}")
    check_target(out_dir, force)  # refuse before any work
    if recover_leftovers(out_dir, note):
        check_target(out_dir, force)  # a restored backup is an existing DIR
    progress(f"load {cell_file}")
    cell = load_cell(cell_file)
    robots = [load_robot(spec) for spec in cell.robots]
    check_inputs(out_dir, cell.input_files())  # never over the cell's own files
    if postprocessor:
        name, post = postprocessor, postprocessors.get(postprocessor)
    else:
        name = cell.process.postprocessor
        post = postprocessors.get(name, source=str(cell.path), key="process.postprocessor")
    refusal = getattr(post, "cell_refusal", None)
    if refusal is not None and (found := refusal(cell)) is not None:  # refused before the planning, not after
        raise InputError(str(cell.path), found[0], f"the {name} post-processor: {found[1]}")
    plan = plan_cell(cell, robots, seed=seed, progress=progress)
    with staged_output(out_dir, force) as tmp:
        progress(f"write {name} programs and reports")
        try:
            post.write(plan, tmp)
        except ValueError as exc:  # what the controller's program cannot express (a post's own limits)
            raise PlanningError(str(cell.path), "process.postprocessor", f"the {name} post-processor cannot write "
                                f"this plan: {exc}") from None
        write_reports(plan, tmp, name)
        if pictures:
            progress("report: pictures")
            try:
                from weldop.pictures import write_pictures

                write_pictures(plan, cell, robots, tmp)
            except ImportError:
                note("pictures skipped: matplotlib is not installed (pip install 'weldop[plots]', or use "
                     "--no-report)")
        if before_replace is not None:
            before_replace()  # last chance before the output replaces DIR
    progress(f"done: {out_dir} (makespan {plan.makespan:.3f} s, {plan.timing_model} timing)")
    return plan
