"""The loader: unit conversion at the edge, and one clear rejection per kind of bad input."""

import copy
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import BASE, IRB2400_URDF, run_weldop, write_cell
from weldop.cell import load_cell
from weldop.errors import InputError

def mutated(fn):
    doc = copy.deepcopy(BASE)
    fn(doc)
    return doc


def rejected(tmp_path, doc=None, text=None) -> InputError:
    path = write_cell(tmp_path, doc, text)
    with pytest.raises(InputError) as info:
        load_cell(path)
    assert info.value.file == str(path)
    return info.value


def test_sample_cell_converts_units(sample_cell):
    cell = sample_cell
    assert cell.name == "whitebody_dual_irb2400"
    assert [r.task for r in cell.robots] == ["T_ROB1", "T_ROB2"]
    assert len(cell.joints) == 31 and sorted(j.id for j in cell.joints) == list(range(1, 32))
    j1 = cell.joint(1)
    np.testing.assert_allclose(j1.position, [-0.5, 0.33, 0.15])
    assert j1.pose == -1 and j1.weld_time_s == 0.5
    np.testing.assert_allclose(cell.robots[0].home, np.radians([0, -30, 0, 0, 60, 0]))
    np.testing.assert_allclose(cell.robots[0].tool.tcp[:3, 3], [0, 0, 0.25])
    np.testing.assert_allclose(cell.robots[1].base[:3, 3], [0, 1.4, 0])
    # yaw -90 deg: robot 2's x axis points to -y
    np.testing.assert_allclose(cell.robots[1].base[:3, 0], [0, -1, 0], atol=1e-12)
    assert cell.process.tcp_speed == pytest.approx(2.0)
    assert cell.process.approach_distance == pytest.approx(0.05)
    # the part mesh is scaled from mm to m: 1.2 m long
    assert cell.workpiece.mesh.extents[0] == pytest.approx(1.2)
    assert {f.name for f in cell.fixtures} == {"clamp_pillar", "support_left", "support_right"}


def test_defaults_apply(tmp_path):
    doc = mutated(lambda d: d.pop("process"))
    cell = load_cell(write_cell(tmp_path, doc))
    assert cell.process.tcp_speed == 2.0 and cell.process.reversal_time_s == 2.0
    assert cell.process.grid_pitch == pytest.approx(0.005) and cell.process.obstacle_threshold == pytest.approx(0.006)


def test_yaml_syntax_error(tmp_path):
    err = rejected(tmp_path, text="name: [unclosed\nrobots: 1\n")
    assert "YAML syntax error" in str(err) and "line" in err.key


@pytest.mark.parametrize(
    "mutate, key, expected",
    [
        (lambda d: d["weld_joints"][0].update(colour="red"), "weld_joints[0].colour", "unknown key"),
        (lambda d: d.update(robot=[]), "robot", "unknown key"),
        (lambda d: d["robots"][1]["tool"].pop("mass_kg"), "robots[1].tool.mass_kg", "missing key"),
        (lambda d: d.pop("workpiece"), "workpiece", "missing key"),
        (lambda d: d["weld_joints"][3].update(position_mm="abc"), "weld_joints[3].position_mm", "list of 3 numbers"),
        (lambda d: d["weld_joints"][3].update(position_mm=[1, 2]), "weld_joints[3].position_mm", "list of 3 numbers"),
        (lambda d: d["weld_joints"][3].update(id="7"), "weld_joints[3].id", "integer"),
        (lambda d: d["weld_joints"][3].update(id=7.5), "weld_joints[3].id", "integer"),
        (lambda d: d["process"].update(tcp_speed_mm_s=True), "process.tcp_speed_mm_s", "number"),
        (lambda d: d["process"].update(tcp_speed_mm_s=-5), "process.tcp_speed_mm_s", "> 0"),
        (lambda d: d["process"].update(clearance_margin_mm=0), "process.clearance_margin_mm", "> 0"),
        (lambda d: d["robots"][0].update(home_deg=[0, 0, 0, 0, 0]), "robots[0].home_deg", "list of 6"),
        (lambda d: d["weld_joints"][2]["position_mm"].__setitem__(1, float("nan")), "weld_joints[2].position_mm[1]",
         "finite"),
        (lambda d: d["robots"][0]["base_frame"]["xyz_mm"].__setitem__(0, float("inf")),
         "robots[0].base_frame.xyz_mm[0]", "finite"),
        (lambda d: d["weld_joints"][4].update(normal=[0, 0, 0]), "weld_joints[4].normal", "non-zero length"),
        (lambda d: d["weld_joints"][4].update(normal=[1e-300, 0, 0]), "weld_joints[4].normal", "non-zero length"),
        (lambda d: d["weld_joints"][5].update(id=1), "weld_joints[5].id", "unique id"),
        (lambda d: d["weld_joints"][6].update(pose=2), "weld_joints[6].pose", "1, -1 or 0"),
        (lambda d: d["weld_joints"][6].update(pose="1"), "weld_joints[6].pose", "1, -1 or 0"),
        (lambda d: d["weld_joints"][6].update(pose=True), "weld_joints[6].pose", "1, -1 or 0"),
        (lambda d: d["robots"][1].update(task="T_ROB1"), "robots[1].task", "unique task"),
        (lambda d: d["robots"].extend(copy.deepcopy(d["robots"]) * 2), "robots", "2 to 4 robots"),
        (lambda d: d["robots"].pop(), "robots", "2 to 4 robots"),
        (lambda d: d["robots"][0].update(task="1ROB"), "robots[0].task", "RAPID identifier"),
        (lambda d: d["robots"][0]["base_frame"].update(quat_wxyz=[1, 0, 0, 0]), "robots[0].base_frame.quat_wxyz",
         "not both"),
        (lambda d: d["process"].update(weld_routine="laser"), "process.weld_routine", "generic, spotware"),
        (lambda d: d["fixtures"][0].update(cylinder={"radius_mm": 5, "length_mm": 5}), "fixtures[0]", "exactly one of"),
        (lambda d: d["fixtures"][0]["box"].update(size_mm=[60, 0, 950]), "fixtures[0].box.size_mm[1]", "> 0"),
        (lambda d: d["robots"][0].update(joint_limits_deg=[None, [-120, 90], None, None, None, None]),
         "robots[0].joint_limits_deg[1]", "within the URDF"),
        (lambda d: d["robots"][0].update(joint_limits_deg=[None, [30, 10], None, None, None, None]),
         "robots[0].joint_limits_deg[1]", "lower < upper"),
        (lambda d: d["weld_joints"].clear(), "weld_joints", "non-empty list"),
        (lambda d: d["process"].update(sequencer="annealing"), "process.sequencer", "gcpso-ls"),
        (lambda d: d["process"].update(sequencer_iterations=1), "process.sequencer_iterations", ">= 2"),
        (lambda d: d.update(seed=-1), "seed", "non-negative"),
        (lambda d: d["weld_joints"][3].update(id=-4), "weld_joints[3].id", "from 0 to 99999999"),
        (lambda d: d["weld_joints"][5]["position_mm"].__setitem__(2, 400.0), "weld_joints[5].position_mm",
         "joint 6 is"),
        (lambda d: d["workpiece"].update(joint_tolerance_mm=0), "workpiece.joint_tolerance_mm", "> 0"),
        (lambda d: d["weld_joints"][3].update(id=10**12), "weld_joints[3].id", "32 characters"),
        (lambda d: d["process"].update(grid_pitch_mm=0.01), "process.grid_pitch_mm", "cubes"),
        (lambda d: d["process"].update(sequencer_population=5000, sequencer_iterations=5000),
         "process.sequencer_iterations", "limit"),
        (lambda d: d["process"].update(approach_distance_mm=5000), "process.approach_distance_mm", "at most"),
        (lambda d: d["weld_joints"][3].update(weld_time_s=1e6), "weld_joints[3].weld_time_s", "at most"),
        (lambda d: d["robots"][0]["jerk_limits_deg_s3"].__setitem__(2, 1e-9), "robots[0].jerk_limits_deg_s3[2]",
         "at least 1"),
        (lambda d: d["robots"][1]["gun"].update(close_output="doGun1Close"), "robots[1].gun.close_output",
         "same gun signal"),
        (lambda d: d["robots"][1]["gun"].update(close_output="DOGUN1CLOSE"), "robots[1].gun.close_output",
         "ignores case"),
        (lambda d: d["robots"][1].update(task="t_rob1"), "robots[1].task", "ignores case"),
        (lambda d: d["robots"][1]["tool"].update(name="TGUN1"), "robots[1].tool.name", "ignores case"),
        (lambda d: d["robots"][0]["tool"].update(name="wobjPart"), "robots[0].tool.name", "declares itself"),
        (lambda d: d["robots"][0]["gun"].update(open_output="taskList"), "robots[0].gun.open_output",
         "declares itself"),
        (lambda d: d["robots"][0]["gun"].update(open_output="pW012"), "robots[0].gun.open_output", "declares itself"),
        (lambda d: d["robots"][0]["gun"].update(open_output="tGun1"), "robots[0].gun.open_output", "also used"),
        (lambda d: d["robots"][0]["gun"].update(valve="x"), "robots[0].gun.valve", "unknown key"),
        (lambda d: d["process"].update(weld_routine="spotware"), "robots[0].gun.spotdata", "missing key"),
        (lambda d: d["robots"][1]["gun"].update(spotdata="doGun1Close"), "robots[1].gun.spotdata", "also used"),
        (lambda d: d["robots"][0]["tool"].update(name="pA1000"), "robots[0].tool.name", "declares itself"),
        (lambda d: d["robots"][0]["gun"].update(open_output="syncPoint"), "robots[0].gun.open_output",
         "declares itself"),
        (lambda d: d["process"].update(cycle={"done_output": "doGun2Open"}), "robots[1].gun.open_output",
         "also used at process.cycle.done_output"),
        (lambda d: d["process"].update(cycle={"start_input": "AtHome"}), "process.cycle.start_input",
         "declares itself"),
        (lambda d: d["process"].update(cycle={"start": "diStart"}), "process.cycle.start", "unknown key"),
        (lambda d: d["process"].update(sync_timeout_s=0), "process.sync_timeout_s", "> 0"),
        (lambda d: d["process"].update(advanced={"swarm": {}}), "process.advanced.swarm", "unknown key"),
        (lambda d: d["process"].update(advanced={"interlocks": {"sweep_joint_step": 1}}),
         "process.advanced.interlocks.sweep_joint_step", "unknown key"),
        (lambda d: d["process"].update(advanced={"interlocks": {"sweep_tcp_step_mm": 0}}),
         "process.advanced.interlocks.sweep_tcp_step_mm", "> 0"),
        (lambda d: d["process"].update(advanced={"assignment": {"kicks": 2.5}}), "process.advanced.assignment.kicks",
         "integer"),
        (lambda d: d["process"].update(advanced={"sequencing": {"exact_up_to": 20}}),
         "process.advanced.sequencing.exact_up_to", "<= 12"),
        (lambda d: d["process"].update(advanced={"sequencing": {"measured_slack_s": -0.1}}),
         "process.advanced.sequencing.measured_slack_s", ">= 0"),
        (lambda d: d["process"].update(advanced={"ant_colony": {"ants": 0}}), "process.advanced.ant_colony.ants",
         ">= 1"),
        (lambda d: d["process"].update(advanced={"joint_space": {"quicken_trials": 1000000000}}),
         "process.advanced.joint_space.quicken_trials", "<= 100000, got 1000000000"),
        (lambda d: d["process"].update(advanced={"joint_space": {"quicken_step_deg": 0}}),
         "process.advanced.joint_space.quicken_step_deg", "> 0"),
        (lambda d: d["process"].update(advanced={"assignment": {"quick_population": 1}}),
         "process.advanced.assignment.quick_population", ">= 2"),
        (lambda d: d["process"].update(advanced={"ant_colony": {"ants": 5000, "iterations": 5000}}),
         "process.advanced.ant_colony", "limit"),
        (lambda d: d.update(weld_joints_frame="world"), "weld_joints_frame", "only with weld_joints_file"),
        (lambda d: d["process"].update(home_speed_mm_s=-1), "process.home_speed_mm_s", "> 0"),
        (lambda d: (d["process"].update(weld_routine="spotware"), [r["gun"].update(
            spotdata="spotDataOfTheLeftRobotGunAbcdef", gundata="g", spotdata_value="[{schedule}]", gundata_value="[1]")
            for r in d["robots"]]), "robots[0].gun.spotdata", "32 characters"),
    ],
)
def test_rejects_bad_values(tmp_path, mutate, key, expected):
    err = rejected(tmp_path, mutated(mutate))
    assert err.key == key
    assert expected in err.expected


def test_missing_mesh(tmp_path):
    err = rejected(tmp_path, mutated(lambda d: d["workpiece"].update(mesh="nothere.stl")))
    assert err.key == "workpiece.mesh" and "file not found" in err.expected


def test_unreadable_mesh(tmp_path):
    (tmp_path / "garbage.stl").write_bytes(b"\x00\x01 this is not a mesh")
    err = rejected(tmp_path, mutated(lambda d: d["workpiece"].update(mesh="garbage.stl")))
    assert err.key == "workpiece.mesh" and "cannot read mesh" in err.expected


def test_duplicate_yaml_key_is_refused(tmp_path):
    text = write_cell(tmp_path).read_text()
    text += "weld_joints:\n  - {id: 1, position_mm: [0, 0, 0], normal: [0, 0, 1], pose: 1}\n"
    err = rejected(tmp_path, text=text)
    assert "duplicate key 'weld_joints'" in err.expected and err.key.startswith("line ")


def test_mesh_with_a_nan_vertex_is_refused_from_the_raw_file(tmp_path):
    import trimesh

    mesh = trimesh.creation.box(extents=[100, 100, 2])
    lines = trimesh.exchange.obj.export_obj(mesh).splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("v "))
    parts = lines[k].split()
    lines[k] = " ".join([parts[0], "nan"] + parts[2:])
    (tmp_path / "holey.obj").write_text("\n".join(lines) + "\n")
    err = rejected(tmp_path, mutated(lambda d: d["workpiece"].update(mesh="holey.obj")))
    assert err.key == "workpiece.mesh" and "non-finite" in err.expected


def test_negative_seed_on_the_command_line(tmp_path, capsys):
    from weldop import cli

    assert cli.main(["plan", str(write_cell(tmp_path)), "--out", str(tmp_path / "o"), "--seed", "-1"]) == 2
    assert "--seed" in capsys.readouterr().err and not (tmp_path / "o").exists()


def test_missing_urdf(tmp_path):
    doc = mutated(lambda d: None)
    path = write_cell(tmp_path, doc)
    text = path.read_text().replace(str(IRB2400_URDF), "missing.urdf", 1)
    err = rejected(tmp_path, text=text)
    assert err.key == "robots[0].urdf" and "file not found" in err.expected


def test_unreadable_urdf(tmp_path):
    (tmp_path / "bad.urdf").write_text("<robot name='x'><link name='a'><joint oops")
    path = write_cell(tmp_path)
    text = path.read_text().replace(str(IRB2400_URDF), "bad.urdf", 1)
    err = rejected(tmp_path, text=text)
    assert err.key == "robots[0].urdf" and "cannot read URDF" in err.expected


def test_urdf_without_flange_frame(tmp_path):
    err = rejected(tmp_path, mutated(lambda d: d["robots"][1].update(flange_frame="flange_plate")))
    assert err.key == "robots[1].flange_frame" and "'flange_plate' is not one" in err.expected


def test_cli_bad_input_is_one_line_exit_2(tmp_path):
    path = write_cell(tmp_path, mutated(lambda d: d["weld_joints"][12].update(pose=3)))
    res = run_weldop("check", path)
    assert res.returncode == 2
    assert "Traceback" not in res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1
    assert str(path) in lines[0] and "weld_joints[12].pose" in lines[0] and "expected 1, -1 or 0" in lines[0]


def test_cli_missing_cell_file(tmp_path):
    res = run_weldop("check", tmp_path / "none.yaml")
    assert res.returncode == 2 and "cell file not found" in res.stderr and "Traceback" not in res.stderr


def test_cycle_and_start_settings_load(tmp_path):
    doc = copy.deepcopy(BASE)
    doc["process"].update(sync_timeout_s=30, home_speed_mm_s=100, home_tolerance_deg=0.5,
                          cycle={"start_input": "diStart", "part_present_input": "diPart", "done_output": "doDone"})
    p = load_cell(write_cell(tmp_path, doc)).process
    assert (p.sync_timeout_s, p.home_speed, p.home_tolerance) == (30.0, 0.1, pytest.approx(math.radians(0.5)))
    assert (p.cycle_start_input, p.part_present_input, p.cycle_done_output) == ("diStart", "diPart", "doDone")


def test_advanced_options_reach_the_algorithms_in_si(tmp_path):
    from weldop.plan.options import planner_options

    doc = copy.deepcopy(BASE)
    doc["process"]["advanced"] = {"interlocks": {"sweep_joint_step_deg": 2, "sweep_tcp_step_mm": 3, "rechecks": 0},
                                  "sequencing": {"exact_up_to": 0, "measured_rounds": 0, "measured_slack_s": 0.5},
                                  "joint_space": {"max_iterations": 50},
                                  "ant_colony": {"beta": 9.5}}
    opts = planner_options(load_cell(write_cell(tmp_path, doc)).process.advanced)
    assert opts.interlocks.sweep_joint_step == pytest.approx(math.radians(2))
    assert opts.interlocks.sweep_tcp_step == 0.003
    assert opts.interlocks.rechecks == 0 and opts.sequencing.exact_up_to == 0 and opts.ant_colony.beta == 9.5
    assert opts.sequencing.measured_rounds == 0 and opts.sequencing.measured_slack == 0.5
    assert opts.program.joint_space.max_iterations == 50 == opts.joint_space.max_iterations
    assert opts.assignment == planner_options({}).assignment  # untouched sections keep their defaults


def test_a_part_in_the_wrong_units_is_refused_with_the_hint(tmp_path):
    """The sample's part written in metres while the cell says mm (the default): no joint is
    on it, and every one would be on the part 1000 times larger."""
    import trimesh
    import yaml

    doc = copy.deepcopy(BASE)
    path = write_cell(tmp_path, doc)
    mesh = trimesh.load(tmp_path / "part.stl")
    mesh.apply_scale(0.001)
    mesh.export(tmp_path / "part.stl")
    with pytest.raises(InputError) as info:
        load_cell(path)
    err = info.value
    assert err.key.endswith(".position_mm") and "31 joints are off it" in err.expected
    assert "check workpiece.mesh_units (the mesh looks to be in m)" in err.expected
    text = yaml.safe_load(path.read_text())
    text["workpiece"]["mesh_units"] = "m"  # said so, it loads
    path.write_text(yaml.safe_dump(text, sort_keys=False))
    assert len(load_cell(path).joints) == 31


def test_tong_x_parallel_to_normal_rejected(tmp_path):
    err = rejected(tmp_path, mutated(lambda d: d["weld_joints"][0].update(tong_x=[0, 0, 2])))
    assert err.key == "weld_joints[0].tong_x" and "not parallel" in err.expected


def test_quaternion_pose(tmp_path):
    s = math.sqrt(0.5)
    doc = mutated(lambda d: d["robots"][0]["base_frame"].update(rpy_deg=None))
    doc["robots"][0]["base_frame"] = {"xyz_mm": [0, -1250, 0], "quat_wxyz": [s, 0, 0, s]}
    cell = load_cell(write_cell(tmp_path, doc))
    np.testing.assert_allclose(cell.robots[0].base[:3, :3], BASE_ROT_Z90, atol=1e-12)


BASE_ROT_Z90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def test_tool_inertia_estimate_matches_the_solid_body_formulas():
    from weldop.cell.model import Primitive, Tool

    m, (a, b, c), d = 10.0, (0.1, 0.2, 0.3), 0.25
    box = Primitive("box", np.eye(4), size=(a, b, c))
    tool = Tool("t", np.eye(4), m, (0.0, 0.0, 0.0), (box,))
    want = (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)
    assert tool.inertia() == pytest.approx(want)
    shifted = np.eye(4)
    shifted[2, 3] = d  # the same box 250 mm out along z: parallel-axis terms on x and y
    tool = Tool("t", np.eye(4), m, (0.0, 0.0, 0.0), (Primitive("box", shifted, size=(a, b, c)),))
    ix, iy, iz = tool.inertia()
    assert (ix, iy, iz) == pytest.approx((m * (b * b + c * c) / 12 + m * d * d, m * (a * a + c * c) / 12 + m * d * d,
                                          m * (a * a + b * b) / 12))
    cyl = Tool("t", np.eye(4), m, (0.0, 0.0, 0.0), (Primitive("cylinder", np.eye(4), radius=0.07, length=0.15),))
    assert cyl.inertia()[2] == pytest.approx(m * 0.07 ** 2 / 2)
    assert Tool("t", np.eye(4), m, (0, 0, 0), (), (1.0, 2.0, 3.0)).inertia() == (1.0, 2.0, 3.0)


def test_urdf_with_a_missing_collision_mesh_is_refused_in_one_line(tmp_path):
    text = IRB2400_URDF.read_text()
    a = text.index("<collision>", text.index('<link name="link_2"'))
    b = text.index("</collision>", a) + len("</collision>")
    broken = text[:a] + '<collision><geometry><mesh filename="meshes/link_2.stl"/></geometry></collision>' + text[b:]
    (tmp_path / "robot.urdf").write_text(broken)
    path = write_cell(tmp_path)
    path.write_text(path.read_text().replace(str(IRB2400_URDF), "robot.urdf", 1))
    res = subprocess.run([sys.executable, "-m", "weldop", "check", str(path)], capture_output=True, text=True)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert "robots[0].urdf" in res.stderr and "link_2" in res.stderr and "not found" in res.stderr


def test_urdf_parse_error_is_one_line_on_stderr(tmp_path):
    (tmp_path / "bad.urdf").write_text("<robot name='x'><link name='a'><joint oops")
    path = write_cell(tmp_path)
    path.write_text(path.read_text().replace(str(IRB2400_URDF), "bad.urdf", 1))
    res = subprocess.run([sys.executable, "-m", "weldop", "check", str(path)], capture_output=True, text=True)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr


def test_older_cells_process_io_becomes_each_robots_own_signals(tmp_path):
    doc = copy.deepcopy(BASE)
    for r in doc["robots"]:
        r.pop("gun")
    doc["process"]["io"] = {"close_output": "doGunClose", "open_output": "doGunOpen"}
    cell = load_cell(write_cell(tmp_path, doc))
    guns = [s.gun_io for s in cell.robots]
    assert [g.close_output for g in guns] == ["doGunClose_T_ROB1", "doGunClose_T_ROB2"]
    assert [g.open_output for g in guns] == ["doGunOpen_T_ROB1", "doGunOpen_T_ROB2"]


def test_urdf_joint_without_velocity_is_refused(tmp_path):
    text = IRB2400_URDF.read_text()
    a = text.index('velocity="', text.index('<joint name="joint_2"')) + len('velocity="')
    (tmp_path / "slow.urdf").write_text(text[:a] + "0" + text[text.index('"', a):])
    path = write_cell(tmp_path)
    path.write_text(path.read_text().replace(str(IRB2400_URDF), "slow.urdf", 1))
    err = rejected(tmp_path, text=path.read_text())
    assert err.key == "robots[0].urdf" and "joint(s) 2" in err.expected and "velocity" in err.expected


def test_non_printable_characters_in_a_key_stay_on_one_line(tmp_path, capsys):
    from weldop import cli

    doc = copy.deepcopy(BASE)
    doc["process"]["bad\nkey\x07"] = 1
    code = cli.main(["check", str(write_cell(tmp_path, doc))])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "bad\\nkey\\x07" in err
