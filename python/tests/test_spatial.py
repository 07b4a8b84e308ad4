"""Spatial scenes from Python against the CLI on GRAB with its loop: `Scene.solve` and
`Scene.modes` against the JSON lines of `cableloop solve` and `cableloop modes` (every number
the same double), `run` and `simulate` against their CSV files; the planar `modes` against
the CLI's too; what is not built for spatial scenes says so."""

import json

import numpy as np
import pytest

import cableloop

from conftest import ROOT, SCENE
from test_solve import same
from test_studies import assert_columns, same_files

GRAB = ROOT / "scenes" / "grab33_loop.toml"


@pytest.fixture(scope="module")
def grab():
    return cableloop.Scene.load(GRAB)


def test_a_spatial_scene_loads_with_its_dimension(grab, scene):
    assert grab.dimension == 3 and scene.dimension == 2
    assert grab.via_points.shape == (5, 3) and grab.exits.shape == (4, 3)
    assert grab.anchors.shape == (4, 3) and len(grab.gravity) == 3 and len(grab.com) == 3
    assert grab.cables == ["C1", "C2", "C3", "C4"] and grab.has_mechanism
    (loop,) = grab.loops
    assert loop["name"] == "loop" and len(loop["drum_axis"]) == 3
    assert "spatial" in repr(grab)


def cli_json(cli, *args):
    return [json.loads(line) for line in cli(*args).stdout.splitlines()]


# The via points, a point between them, and one above the exits (no taut equilibrium).
POINTS = [[-0.5, 0.8, -0.2], [0.0, 1.5, -0.2], [-0.25, 1.18, -0.6], [-0.3, 1.0, -0.4], [0.0, 1.0, 2.0]]
DELTAS = [0.0, 10.0, 1e-7]


def test_solve_matches_the_cli_to_the_last_digit(cli, grab):
    at = [f"--at={x},{y},{z}" for x, y, z in POINTS]
    lines = cli_json(cli, "solve", GRAB, *at, *[f"--delta-t={d}" for d in DELTAS])
    r = grab.solve(POINTS, delta_t=DELTAS)
    n, d, m = len(POINTS), len(DELTAS), 4
    assert r["rpy_deg"].shape == (n, d, 3) and r["quaternion_wrap"].shape == (n, d, 4)
    assert r["tensions"].shape == (n, d, m) and r["slack"].dtype == bool
    physical = 0
    for k in range(n):
        for j in range(d):
            c = lines[k * d + j]
            assert c["p"] == POINTS[k] and c["delta_t"] == DELTAS[j]
            for suffix, key in (("", "statics"), ("_wrap", "statics_wrap")):
                s = c[key]
                if "rpy_deg" in s:
                    physical += 1
                    same(r[f"rpy_deg{suffix}"][k, j], s["rpy_deg"])
                    same(r[f"quaternion{suffix}"][k, j], s["quaternion"])
                    same(r[f"angle_deg{suffix}"][k, j], s["angle_deg"])
                    same(r[f"tensions{suffix}"][k, j], s["tensions"])
                    same(r[f"lengths{suffix}"][k, j], s["lengths"])
                    same(r[f"residual{suffix}"][k, j], s["residual"])
                    same(r[f"hessian_min_eig{suffix}"][k, j], s["hessian_min_eig"])
                    assert r[f"taut{suffix}"][k, j] == s["taut"]
                    assert r[f"stable{suffix}"][k, j] == s["stable"]
                    assert not r[f"slack{suffix}"][k, j].any()
                    # GRAB's pulleys: where each cable leaves its pulley, as the JSON says.
                    for i, p in enumerate(s["pulleys"]):
                        same(r[f"pulley_exit{suffix}"][k, j, i], p["exit"])
                        same(r[f"pulley_wrap_deg{suffix}"][k, j, i], p["wrap_deg"])
                        same(r[f"swivel_deg{suffix}"][k, j, i], p["swivel_deg"])
                else:
                    assert np.isnan(r[f"rpy_deg{suffix}"][k, j]).all()
                    assert not r[f"taut{suffix}"][k, j]
                    names = [n for n, x in zip(r["cables"], r[f"slack{suffix}"][k, j]) if x]
                    assert names == s["no_physical_slack"]
                p = s["parasitic"]
                same(r[f"parasitic_deg{suffix}"][k, j], p and p["angle_deg"])
                same(r[f"parasitic_vector_deg{suffix}"][k, j], p and p["rotation_vector_deg"] or [None] * 3)
                assert r[f"equilibria{suffix}"][k, j] == len(s["equilibria"])
    assert physical == 2 * (n - 1) * d, "every point but the last is physical"
    # A tilt of 1e-7 N is finite and its rotation vector's norm is its angle.
    v, a = r["parasitic_vector_deg"][0, 2], r["parasitic_deg"][0, 2]
    assert a > 0 and abs(np.linalg.norm(v) / a - 1) < 1e-9


@pytest.mark.parametrize("which", ["spatial", "planar"])
def test_modes_match_the_cli_to_the_last_digit(cli, grab, scene, which):
    if which == "spatial":
        sc, path, pts = grab, GRAB, POINTS
    else:
        sc, path, pts = scene, SCENE, [[-1.0, 0.0], [0.0, 1.0], [0.0, 3.5]]
    at = ["--at=" + ",".join(map(str, p)) for p in pts]
    deltas = [0.0, 10.0]
    lines = cli_json(cli, "modes", path, *at, *[f"--delta-t={d}" for d in deltas])
    r = sc.modes(pts, delta_t=deltas)
    count = 8 if which == "spatial" else 5
    assert r["frequencies_hz"].shape == (len(pts), 2, count)
    assert r["modes"].shape == (len(pts), 2, count, count)
    with_modes = 0
    for k in range(len(pts)):
        for j in range(2):
            c = lines[k * 2 + j]
            assert r["coordinates"] == c["coordinates"]
            assert r["taut"][k, j] == c["taut"] and r["stable"][k, j] == c["stable"]
            if c["frequencies_hz"] is None:
                assert np.isnan(r["frequencies_hz"][k, j]).all()
                continue
            with_modes += 1
            same(r["frequencies_hz"][k, j], c["frequencies_hz"])
            same(r["damping_ratios"][k, j], c["damping_ratios"])
            same(r["modes"][k, j], c["modes"])
            if which == "spatial":
                same(r["rpy_deg"][k, j], c["rpy_deg"])
                same(r["quaternion"][k, j], c["quaternion"])
            else:
                same(r["theta_deg"][k, j], c["theta_deg"])
    assert with_modes == 2 * (len(pts) - 1), "every point but the last has modes"


def test_run_and_simulate_match_the_cli(cli, tmp_path, grab, keep_rrd):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli("run", GRAB, "--out", cli_dir)
    r = grab.run(out=py_dir)
    assert assert_columns(r["results"], cli_dir / "results.csv") == 5 * 4
    same_files(cli_dir, py_dir, ["results.csv"])
    keep_rrd(py_dir / "recording.rrd")
    cli("simulate", GRAB, "--duration", "2", "--out", cli_dir)
    r = grab.simulate(duration=2.0, out=py_dir)
    assert assert_columns(r["dynamic"], cli_dir / "dynamic.csv") > 100
    same_files(cli_dir, py_dir, ["dynamic.csv"])
    keep_rrd(py_dir / "dynamic.rrd")


def test_map_matches_the_cli(cli, tmp_path, grab, keep_rrd):
    """A 5 × 4 × 2 box and two loads: map.csv's columns, shaped (nz, ny, nx, D) in its order
    (z outer, then y, x, δt innermost), against the CLI's file; the axes are the cells'."""
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    box = [-0.6, 0.1, 0.7, 1.6, -0.6, -0.2]
    cli("map", GRAB, "--region=" + ",".join(map(str, box)), "--grid", "5,4,2",
        "--delta-t", "0", "--delta-t", "10", "--out", cli_dir)
    r = grab.map(region=box, grid=[5, 4, 2], delta_t=[0, 10], out=py_dir)
    same_files(cli_dir, py_dir, ["map.csv"])
    keep_rrd(py_dir / "map.rrd")
    m, axes = r["map"], r["axes"]
    assert m["parasitic_wrap_deg"].shape == (2, 4, 5, 2) and r["grid"] == (5, 4, 2)
    # A text column (interference) comes shaped as an object array: flattened to a list.
    flat = {k: (lambda a: a.tolist() if a.dtype == object else a)(np.asarray(v).reshape(-1))
            for k, v in m.items()}
    assert_columns(flat, cli_dir / "map.csv")
    assert np.array_equal(m["z"][:, 0, 0, 0], axes["z"]) and np.array_equal(m["x"][0, 0, :, 0], axes["x"])
    assert np.array_equal(m["y"][0, :, 0, 0], axes["y"]) and list(axes["delta_t"]) == [0, 10]
    assert m["physical_wrap"].sum() > 0  # the scene's contact model is the drum's
    with pytest.raises(cableloop.InputError, match=r"region: takes 6 numbers"):
        grab.map(region=[0, 1, 0, 1])


def test_a_load_per_loop_matches_the_cli(cli):
    """GRAB with two loops: `delta_t` items of one δt per loop, as `--delta-t 10,0`."""
    two = ROOT / "scenes" / "grab33_two_loops.toml"
    sc = cableloop.Scene.load(two)
    loads = [[10.0, 0.0], [0.0, 10.0], 10.0]
    lines = cli_json(cli, "solve", two, "--at=-0.25,1.18,-0.6", "--delta-t", "10,0",
                     "--delta-t", "0,10", "--delta-t", "10")
    r = sc.solve([[-0.25, 1.18, -0.6]], delta_t=loads)
    assert r["delta_t"].tolist() == [[10, 0], [0, 10], [10, 10]]
    for j, c in enumerate(lines):
        same(r["rpy_deg"][0, j], c["statics"]["rpy_deg"])
        same(r["tensions_wrap"][0, j], c["statics_wrap"]["tensions"])
    m = sc.modes([[-0.25, 1.18, -0.6]], delta_t=[[10.0, 0.0]])
    (c,) = cli_json(cli, "modes", two, "--at=-0.25,1.18,-0.6", "--delta-t", "10,0")
    same(m["frequencies_hz"][0, 0], c["frequencies_hz"])
    with pytest.raises(cableloop.InputError, match="3 values of δt given, but the robot has 2 loop"):
        sc.solve([[-0.25, 1.18, -0.6]], delta_t=[[1.0, 2.0, 3.0]])


def test_run_and_map_take_a_load_per_loop(cli, tmp_path):
    """GRAB with two loops: the study's `[10.0, 0.0]` in `run`, `delta_t` items per loop in
    `map`, each loop's δt a column of its own, the files the CLI's byte for byte."""
    two = ROOT / "scenes" / "grab33_two_loops.toml"
    sc = cableloop.Scene.load(two)
    assert sc.delta_t == [0.0, [10.0, 0.0], [0.0, 10.0], 10.0]
    cli("run", two, "--no-sim", "--no-rrd", "--out", tmp_path / "cli")
    r = sc.run(out=tmp_path / "py", sim=False, rrd=False)
    same_files(tmp_path / "cli", tmp_path / "py", ["results.csv"])
    assert list(r["results"]["delta_t_loop_b"][:4]) == [0, 0, 10, 10]
    cli("map", two, "--grid", "3,2,1", "--delta-t", "10,0", "--delta-t", "0", "--no-rrd",
        "--out", tmp_path / "cm")
    m = sc.map(grid=[3, 2, 1], delta_t=[[10.0, 0.0], 0.0], out=tmp_path / "pm", rrd=False)
    same_files(tmp_path / "cm", tmp_path / "pm", ["map.csv"])
    assert m["axes"]["delta_t"].tolist() == [[10, 0], [0, 0]]
    assert m["map"]["delta_t_loop"].shape == (1, 2, 3, 2)


def test_the_dynamic_run_takes_a_load_per_loop(cli, tmp_path, scene):
    two = ROOT / "scenes" / "grab33_two_loops.toml"
    cli("simulate", two, "--delta-t", "10,0", "--duration", "2", "--no-rrd", "--out", tmp_path / "cli")
    r = cableloop.Scene.load(two).simulate(out=tmp_path / "py", duration=2.0, delta_t=[10.0, 0.0], rrd=False)
    same_files(tmp_path / "cli", tmp_path / "py", ["dynamic.csv"])
    assert abs(r["dynamic"]["loop_b_dt_sim"][0]) < 0.1 and abs(r["dynamic"]["loop_dt_sim"][0] - 10) < 0.1
    # The planar run's δt overridden as `simulate --delta-t 0`.
    cli("simulate", SCENE, "--delta-t", "0", "--duration", "1", "--no-rrd", "--out", tmp_path / "c2")
    scene.simulate(out=tmp_path / "p2", duration=1.0, delta_t=0.0, rrd=False)
    same_files(tmp_path / "c2", tmp_path / "p2", ["dynamic.csv"])


def test_compensate_on_a_spatial_scene_matches_the_cli(cli, tmp_path):
    """GRAB with its loop, 3 path samples: the same compensation.csv and table as the CLI's
    (naive and approach1_wrap rows, no Approach 2 in space), the statics' commands within 1e-5°
    of the desired end-effector angle."""
    scene = tmp_path / "grab_comp.toml"
    scene.write_text(GRAB.read_text() + "\n[compensate]\nsamples = 3\ndelta_t = [0.0, 20.0]\n")
    table = cli("compensate", scene, "--out", tmp_path / "cli").stdout
    r = cableloop.Scene.load(scene).compensate(out=tmp_path / "py", progress=False)
    assert assert_columns(r["compensation"], tmp_path / "cli" / "compensation.csv") == 24
    assert r["table"].strip() == table.strip()
    same_files(tmp_path / "cli", tmp_path / "py", ["compensation.csv"])
    c = r["compensation"]
    assert set(c["method"]) == {"naive", "approach1_wrap"} and "pz" in c and "tilt_deg" in c
    statics = np.array(c["method"]) == "approach1_wrap"
    assert np.all(np.abs(c["ee_error_deg"][statics]) < 1e-5)


def test_optimize_on_a_spatial_scene_matches_the_cli(cli, tmp_path, grab):
    cli("optimize", GRAB, "--out", tmp_path / "cli")
    r = grab.optimize(out=tmp_path / "py", progress=False)
    assert_columns(r["optimize"], tmp_path / "cli" / "optimize.csv")
    assert_columns(r["trace"], tmp_path / "cli" / "optimize_trace.csv")
    same_files(tmp_path / "cli", tmp_path / "py", ["optimized.toml", "optimize.csv", "optimize_trace.csv"])
    best = r["scene"]
    assert best.dimension == 3
    # The design moved the drum (three coordinates, its height kept by the closed z bound).
    before, after = grab.design["loops[0].drum_centre"], best.design["loops[0].drum_centre"]
    assert len(after) == 3 and after != before and after[2] == before[2] == 0.26


def test_with_design_on_a_spatial_scene_moves_what_rides_on_the_drum(grab):
    moved = grab.with_design({"loops[0].drum_centre": [-0.16, -0.25, 0.26]})
    d = np.array([-0.01, -0.01, 0.0])
    for i in (0, 1):  # the strands' anchors moved with the drum
        assert np.allclose(np.array(moved.anchors[i]) - np.array(grab.anchors[i]), d, atol=1e-12)
    assert np.array_equal(moved.anchors[2], grab.anchors[2])
    with pytest.raises(cableloop.InputError, match="takes 3 finite number"):
        grab.with_design({"loops[0].drum_centre": [0.0, 0.0]})


def test_what_spatial_scenes_do_not_take_yet_says_so(grab):
    with pytest.raises(cableloop.InputError, match=r"\(N, 3\) array .*the scene is spatial"):
        grab.solve([[0.0, 1.0]])
    with pytest.raises(cableloop.InputError, match="not built for spatial scenes yet"):
        cableloop.equilibria(grab, [0.0, 1.0, 0.0])


def test_solve_names_the_interferences_as_the_cli(cli):
    """The lifted paper robot at (0.1, 2.6, 0), δt = 20 N: the strands meet (`C1×C2`), in
    `interference` and `interference_wrap` as in the CLI's statics objects; None where an
    equilibrium is missing is the JSON's null."""
    c3 = ROOT / "scenes" / "cirp2018_3d.toml"
    (line,) = cli_json(cli, "solve", c3, "--at=0.1,2.6,0", "--delta-t", "20")
    r = cableloop.Scene.load(c3).solve([[0.1, 2.6, 0.0], [0.0, 1.0, 0.0]], delta_t=20.0)
    assert r["interference"][0][0] == line["statics"]["interference"] == ["C1×C2"]
    assert r["interference_wrap"][0][0] == line["statics_wrap"]["interference"]
    assert r["interference"][1][0] == []
    # The planar robot names the same pair at the same P (Approach 1's θ, as its CLI line).
    (line,) = cli_json(cli, "solve", SCENE, "--at=0.1,2.6", "--delta-t", "20")
    r = cableloop.Scene.load(SCENE).solve([[0.1, 2.6]], delta_t=20.0)
    assert r["interference"][0][0] == line["interference"] == ["C1×C2"]


COGIRO = ROOT / "scenes" / "cogiro_loop.toml"


@pytest.fixture(scope="module")
def cogiro():
    return cableloop.Scene.load(COGIRO)


def test_a_redundant_scene_loads_and_the_studies_say_why_not(cogiro, grab, scene):
    assert cogiro.robot_class == "redundant"
    assert grab.robot_class == "under-constrained" and scene.robot_class == "under-constrained"
    assert len(cogiro.cables) == 9
    with pytest.raises(cableloop.InputError, match="`cableloop solve` gives its tension"):
        cogiro.modes([[0.0, 0.0, 2.0]])
    with pytest.raises(cableloop.InputError, match="this one is under-constrained"):
        grab.solve([[0.0, 1.0, -0.2]], rpy_deg=[0, 0, 0])


def test_a_held_robot_solves_as_the_cli_to_the_last_digit(cli, cogiro):
    """CoGiRo with its loop at three desired poses (tilted 2° in roll) and three loads: the
    winches, both distributions and the held rest against `cableloop solve --rpy`'s JSON."""
    points = [[0.0, 0.0, 2.0], [-3.0, 2.0, 2.5], [1.0, -1.0, 1.5]]
    deltas = [0.0, 200.0, -50.0]
    at = [f"--at={x},{y},{z}" for x, y, z in points]
    lines = cli_json(cli, "solve", COGIRO, *at, "--rpy", "2,0,0",
                     *[f"--delta-t={d}" for d in deltas])
    r = cogiro.solve(points, delta_t=deltas, rpy_deg=[2, 0, 0])
    n, d, m = len(points), len(deltas), 9
    assert r["class"] == "redundant" and r["tilt_deg"].shape == (n, d)
    assert r["distribution_closed_form_wrap"].shape == (n, d, m)
    for k in range(n):
        for j in range(d):
            c = lines[k * d + j]
            assert c["p"] == points[k] and c["delta_t"] == deltas[j]
            for suffix, key in (("", "statics"), ("_wrap", "statics_wrap")):
                s = c[key]
                w = s["winches"]
                same(r[f"winch_lengths{suffix}"][k], w["lengths"])
                same(r[f"winch_tensions{suffix}"][k], w["tensions"])
                same(r[f"winch_margin{suffix}"][k], w["margin"])
                assert r[f"redundancy{suffix}"][k] == w["redundancy"] == 2
                for name in ("minimum-norm", "closed-form"):
                    py = name.replace("-", "_")
                    same(r[f"distribution_{py}{suffix}"][k, j], s["distributions"][name]["tensions"])
                    same(r[f"margin_{py}{suffix}"][k, j], s["distributions"][name]["margin"])
                rest = s["rest"]
                for a in ("rpy_deg", "quaternion", "tilt_deg", "displacement", "drum_deg", "tensions"):
                    same(r[f"{a}{suffix}"][k, j], rest[a])
                same(r[f"p_rest{suffix}"][k, j], rest["p"])
                assert r[f"taut{suffix}"][k, j] == rest["taut"]
                assert r[f"stable{suffix}"][k, j] == rest["stable"]
    assert (r["tilt_deg_wrap"][:, 1] > 1e-4).all() and (r["tilt_deg_wrap"][:, 0] < 1e-9).all()


def test_a_held_robot_maps_as_the_cli(cli, tmp_path, cogiro):
    """The wrench-feasible layer on a 4 × 3 plane, two loads, against the CLI's map.csv."""
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli("map", COGIRO, "--grid", "4,3,1", "--delta-t", "0", "--delta-t", "300",
        "--out", cli_dir, "--no-rrd")
    r = cogiro.map(grid=[4, 3, 1], delta_t=[0, 300], out=py_dir, rrd=False)
    same_files(cli_dir, py_dir, ["map.csv"])
    m = r["map"]
    assert m["margin_wrap"].shape == (1, 3, 4, 2)
    flat = {k: np.asarray(v).reshape(-1) for k, v in m.items()}
    assert_columns(flat, cli_dir / "map.csv")
    assert (m["feasible_wrap"] == (m["margin_wrap"] >= 0)).all()


HELD_PLANAR = ROOT / "scenes" / "cirp2018_held.toml"


def test_a_planar_held_robot_solves_and_maps_as_the_cli(cli, tmp_path):
    """The paper's robot held from below (planar, redundant): `solve` takes (N, 2) points and
    returns the held arrays of `cableloop solve`'s JSON (the lift's, z = 0), and `map` the
    CLI's map.csv, over a 3 × 2 grid of the plane."""
    held = cableloop.Scene.load(HELD_PLANAR)
    assert held.robot_class == "redundant" and held.dimension == 2
    points = [[-1.0, 0.0], [0.0, 1.0]]
    deltas = [0.0, 20.0]
    lines = cli_json(cli, "solve", HELD_PLANAR, *[f"--at={x},{y}" for x, y in points],
                     *[f"--delta-t={d}" for d in deltas])
    r = held.solve(points, delta_t=deltas)
    assert r["tilt_deg"].shape == (2, 2) and r["winch_lengths"].shape == (2, 5)
    for k in range(2):
        for j in range(2):
            c = lines[k * 2 + j]
            assert c["p"] == points[k] + [0.0] and c["class"] == "redundant"
            for suffix, key in (("", "statics"), ("_wrap", "statics_wrap")):
                rest = c[key]["rest"]
                same(r[f"winch_lengths{suffix}"][k], c[key]["winches"]["lengths"])
                for a in ("rpy_deg", "tilt_deg", "displacement", "drum_deg", "tensions"):
                    same(r[f"{a}{suffix}"][k, j], rest[a])
    assert (r["tilt_deg_wrap"][:, 1] > 1e-3).all() and (r["tilt_deg_wrap"][:, 0] < 1e-9).all()
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli("map", HELD_PLANAR, "--grid", "3,2", "--delta-t", "0", "--delta-t", "20",
        "--out", cli_dir, "--no-rrd")
    m = held.map(grid=[3, 2], delta_t=[0, 20], out=py_dir, rrd=False)
    same_files(cli_dir, py_dir, ["map.csv"])
    assert m["map"]["margin"].shape == (1, 2, 3, 2)
