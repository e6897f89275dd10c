"""Pictures of a plan (``DIR/report/``): what an engineer looks at instead of the CSV.

- ``cell.glb``: the cell as a 3-D scene (workpiece, fixtures, the robots at home from
  their collision primitives, a marker per weld joint, each robot's TCP path);
- ``paths.png``: the TCP paths from the top and from the side, joint ids, scale in mm;
- ``timeline.png``: the robots on one clock, one row each (travel, approach/retract, weld, waits);
- ``convergence.png``: the sequencer's best cost per iteration for each robot.
matplotlib is optional (extra ``plots``); without it the pictures are skipped with a message.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from weldop.cell.model import Cell
from weldop.errors import printable
from weldop.kinematics.robot import Robot
from weldop.plan.model import Plan

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]
KIND_COLOURS = {"travel": "#9ecae1", "approach": "#fdae6b", "weld": "#e6550d", "wait": "#bdbdbd",
                "reversal": "#756bb1"}


def _rgba(hex_colour: str, alpha: int = 255) -> list[int]:
    h = hex_colour.lstrip("#")
    return [int(h[i:i + 2], 16) for i in (0, 2, 4)] + [alpha]


def _world_points(plan: Plan, rp) -> np.ndarray:
    wobj = plan.wobj
    return np.array([(wobj @ s.pose)[:3, 3] for s in rp.steps])


def cell_scene(plan: Plan, cell: Cell, robots: list[Robot]) -> trimesh.Scene:
    import pinocchio as pin

    from weldop.collision.arm import build_arm_collision

    scene = trimesh.Scene()
    part = cell.workpiece.mesh.copy()
    part.apply_transform(cell.workpiece.pose)
    part.visual.face_colors = [180, 180, 190, 255]
    scene.add_geometry(part, geom_name="workpiece")
    for f in cell.fixtures:
        m = f.world_mesh()
        m.visual.face_colors = [90, 110, 90, 255]
        scene.add_geometry(m, geom_name=f"fixture_{f.name}")
    for k, (rp, robot) in enumerate(zip(plan.robots, robots)):
        ac = build_arm_collision(cell, robot)
        pin.updateGeometryPlacements(robot.model, robot.data, ac.gmodel, ac.gdata, robot.spec.home)
        for i, name in enumerate(ac.robot_names):
            obj = ac.gmodel.geometryObjects[i]
            g = obj.geometry
            if type(g).__name__ == "Box":
                m = trimesh.creation.box(extents=2.0 * np.asarray(g.halfSide))
            elif type(g).__name__ == "Cylinder":
                m = trimesh.creation.cylinder(radius=g.radius, height=2.0 * g.halfLength, sections=24)
            else:
                continue
            m.apply_transform(robot.spec.base @ np.asarray(ac.gdata.oMg[i].homogeneous))
            m.visual.face_colors = _rgba(COLOURS[k % len(COLOURS)])
            scene.add_geometry(m, geom_name=f"{rp.task}_{name}")
        pts = _world_points(plan, rp)
        path = trimesh.load_path(pts)
        scene.add_geometry(path, geom_name=f"{rp.task}_tcp_path")
        for s, p in zip(rp.steps, pts):
            if s.kind == "transition":
                m = trimesh.creation.icosphere(subdivisions=1, radius=0.012)
                m.apply_translation(p)
                m.visual.face_colors = _rgba(KIND_COLOURS["reversal"])
                scene.add_geometry(m, geom_name=f"{rp.task}_{s.target}")
    wobj = cell.workpiece.pose
    for j in cell.joints:
        m = trimesh.creation.icosphere(subdivisions=1, radius=0.008)
        m.apply_translation((wobj @ np.append(j.position, 1.0))[:3])
        m.visual.face_colors = [255, 200, 0, 255]
        scene.add_geometry(m, geom_name=f"weld_{j.id}")
    return scene


def write_pictures(plan: Plan, cell: Cell, robots: list[Robot], out_dir: Path) -> list[Path]:
    """Write DIR/report/*; returns the files. Raises ImportError without matplotlib."""
    import matplotlib  # noqa: F401  (ImportError here: the caller skips the pictures)

    from weldop.parallel import side_by_side

    report = out_dir / "report"
    report.mkdir(parents=True, exist_ok=True)
    # the paths picture (the slowest) in the helper process, the others here
    paths, rest = side_by_side(_pictures_job, [(0, report), (1, report)], state=(plan, cell, robots),
                               build=_pictures_state, args=(plan, cell))
    return rest[:1] + paths + rest[1:]


def _pictures_state(plan: Plan, cell: Cell) -> tuple:
    from weldop.kinematics import load_robot

    return plan, cell, [load_robot(s) for s in cell.robots]


def _pictures_job(state: tuple, index: int, report: Path) -> list[Path]:
    plan, cell, robots = state
    if index == 0:
        return [_paths_png(plan, cell, report / "paths.png")]
    cell_scene(plan, cell, robots).export(report / "cell.glb")
    return [report / "cell.glb", _timeline_png(plan, report / "timeline.png"),
            _convergence_png(plan, report / "convergence.png")]


def _part_outline(ax, cell: Cell, dims: tuple[int, int]) -> None:
    from matplotlib.collections import LineCollection

    part = cell.workpiece.mesh.copy()
    part.apply_transform(cell.workpiece.pose)
    meshes = [(part, "#b0b0b0", 0.6)] + [(f.world_mesh(), "#5a7a5a", 0.8) for f in cell.fixtures]
    for mesh, colour, width in meshes:  # one artist per mesh
        segs = (mesh.vertices[_outline_edges(mesh)] * 1000.0)[:, :, list(dims)]
        ax.add_collection(LineCollection(segs, colors=colour, linewidths=width, zorder=1))
    ax.autoscale_view()


OUTLINE_EDGES = 5000  # a mesh with more edges is outlined by its borders and creases only
CREASE = np.radians(20.0)  # rad between neighbouring faces' normals: a crease


def _outline_edges(mesh) -> np.ndarray:
    """The edges (vertex index pairs) a picture draws of a mesh: all of them, or for a
    fine mesh (a user's STL: the sample's part split to 295 000 triangles took 9.6 s to
    draw) its borders (edges of one face) and creases (``CREASE``)."""
    edges = mesh.edges_unique
    if len(edges) <= OUTLINE_EDGES:
        return edges
    import trimesh

    border = mesh.edges_sorted[trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1)]
    crease = mesh.face_adjacency_edges[mesh.face_adjacency_angles > CREASE]
    return np.concatenate([border.reshape(-1, 2), crease.reshape(-1, 2)])


def _paths_png(plan: Plan, cell: Cell, path: Path) -> Path:
    from matplotlib.figure import Figure

    fig = Figure(layout="constrained", figsize=(12, 11))
    axes = fig.subplots(2, 1, gridspec_kw={"height_ratios": [1.4, 1]})
    views = [((0, 1), "top view (x-y)", "y [mm]"), ((0, 2), "side view (x-z)", "z [mm]")]
    for ax, (dims, title, ylabel) in zip(axes, views):
        placed: list[tuple[float, float]] = []
        _part_outline(ax, cell, dims)
        for k, rp in enumerate(plan.robots):
            pts = _world_points(plan, rp) * 1000.0
            colour = COLOURS[k % len(COLOURS)]
            ax.plot(pts[:, dims[0]], pts[:, dims[1]], color=colour, linewidth=1.3, label=f"{rp.task} TCP path",
                    zorder=3)
            welds = [(s, p) for s, p in zip(rp.steps, pts) if s.kind == "weld"]
            ax.scatter([p[dims[0]] for _, p in welds], [p[dims[1]] for _, p in welds], s=22, color=colour,
                       edgecolor="black", linewidth=0.5, zorder=4)
            trans = [p for s, p in zip(rp.steps, pts) if s.kind == "transition"]
            if trans:
                t = np.array(trans)
                ax.scatter(t[:, dims[0]], t[:, dims[1]], marker="D", s=40, color=KIND_COLOURS["reversal"],
                           zorder=5, label=f"{rp.task} transition point")
            if dims == (0, 1):
                for s, p in welds:
                    # nudge a label up or down until it keeps clear of the labels already placed
                    x, y = p[0], p[1] + 25.0
                    while any(abs(x - px) < 40.0 and abs(y - py) < 28.0 for px, py in placed):
                        y += 28.0 if p[1] >= 0 else -28.0
                    placed.append((x, y))
                    label = ax.annotate(str(s.joint_id), (p[0], p[1]), xytext=(x, y), textcoords="data",
                                        ha="center", va="center", fontsize=8, color=colour, zorder=6,
                                        arrowprops={"arrowstyle": "-", "color": colour, "lw": 0.4})
                    label.set_in_layout(False)
        ax.set_title(title)
        ax.set_xlabel("x [mm] (world)")
        ax.set_ylabel(ylabel)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.25)
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(f"{printable(plan.cell_name)}: TCP paths (dots: welds, numbers: joint ids)")  # one line
    fig.savefig(path, dpi=100)
    return path


def _timeline_png(plan: Plan, path: Path) -> Path:
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    fig = Figure(layout="constrained", figsize=(13, 1.4 + 1.1 * len(plan.robots)))
    ax = fig.subplots()
    for row, rp in enumerate(plan.robots):
        prev_end = 0.0
        for s in rp.steps:
            move = s.t_start - prev_end
            if move > 1e-9:
                kind = "approach" if s.kind in ("weld", "retract") else "travel"
                ax.barh(row, move, left=prev_end, color=KIND_COLOURS[kind], edgecolor="none")
            weld = min(s.weld_time, s.t_end - s.t_start) if s.kind == "weld" else 0.0
            if weld > 1e-9:
                ax.barh(row, weld, left=s.t_start, color=KIND_COLOURS["weld"], edgecolor="none")
            if s.t_end - s.t_start - weld > 1e-9:  # standing at the target: an interlock wait
                ax.barh(row, s.t_end - s.t_start - weld, left=s.t_start + weld, color=KIND_COLOURS["wait"],
                        edgecolor="none")
            prev_end = s.t_end
    for rp_i, rp in enumerate(plan.robots):
        if rp.waits > 0:
            ax.text(rp.end_time, rp_i, f"  waits {rp.waits:.2f} s", va="center", fontsize=8)
    ax.axvline(plan.makespan, color="black", linestyle="--", linewidth=1.2)
    ax.text(plan.makespan, len(plan.robots) - 0.45, f" makespan {plan.makespan:.2f} s", fontsize=9)
    ax.set_yticks(range(len(plan.robots)))
    ax.set_yticklabels([rp.task for rp in plan.robots])
    ax.set_xlabel(f"time [s] ({plan.timing_model} timing, {'both' if len(plan.robots) == 2 else 'all'} robots on "
                  "one clock)")
    handles = [Rectangle((0, 0), 1, 1, color=KIND_COLOURS[k]) for k in ("travel", "approach", "weld", "wait")]
    ax.legend(handles, ["travel (air moves)", "approach / retract", "weld", "interlock wait"], ncol=4,
              loc="upper center", bbox_to_anchor=(0.5, -0.35 if len(plan.robots) < 3 else -0.2), fontsize=8)
    ax.set_xlim(0, plan.makespan * 1.08)
    fig.savefig(path, dpi=100)
    return path


def _convergence_png(plan: Plan, path: Path) -> Path:
    from matplotlib.figure import Figure

    fig = Figure(layout="constrained", figsize=(8, 4.5))
    ax = fig.subplots()
    for k, rp in enumerate(plan.robots):
        if len(rp.curve):
            ax.plot(np.arange(1, len(rp.curve) + 1), rp.curve, color=COLOURS[k % len(COLOURS)], label=rp.task)
    ax.set_xlabel("iteration")
    ax.set_ylabel("best cost [s] (paper's time model)")
    ax.set_title(f"sequencer convergence ({plan.process.sequencer})")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.savefig(path, dpi=100)
    return path
