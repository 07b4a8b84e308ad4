"""Scene.solve and cableloop.equilibria against `cableloop solve` (JSON lines) on the default
scene: every number the same double (the CLI prints the shortest text that reads back as it)."""

import json
import threading
import time

import numpy as np
import pytest

import cableloop

from conftest import SCENE


def points():
    """The via points, a grid over the workspace and beyond it (slack poses, where the arrays
    must hold NaN), and two points outside the frame."""
    xs, ys = np.linspace(-1.6, 1.6, 9), np.linspace(-0.6, 2.4, 7)
    grid = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    scene = cableloop.Scene.load(SCENE)
    return np.vstack([scene.via_points, grid, [[4.0, 1.0], [0.0, 3.5]]])


def cli_lines(cli, tmp_path, pts, deltas):
    csv = tmp_path / "points.csv"
    csv.write_text("x,y\n" + "".join(f"{float(x)!r},{float(y)!r}\n" for x, y in pts))
    args = ["solve", SCENE, "--points", csv] + [f"--delta-t={d}" for d in deltas]
    out = cli(*args).stdout.splitlines()
    assert len(out) == len(pts) * len(deltas)
    return [json.loads(line) for line in out]


def same(a, b):
    """a (from Python) equals b (from the CLI's JSON, None for null) exactly; NaN where null."""
    a = np.asarray(a, dtype=float)
    b = np.asarray([np.nan if v is None else v for v in np.ravel(b)], dtype=float).reshape(a.shape)
    assert np.array_equal(a, b, equal_nan=True), f"{a} != {b}"


def test_solve_matches_the_cli_to_the_last_digit(cli, tmp_path, scene):
    pts, deltas = points(), [0.0, 20.0, -35.0]
    lines = cli_lines(cli, tmp_path, pts, deltas)
    r = scene.solve(pts, delta_t=deltas)
    n, d, m = len(pts), len(deltas), 3
    assert r["theta1_deg"].shape == (n, d) and r["tensions"].shape == (n, d, m)
    assert r["slack"].shape == (n, d, m) and r["slack"].dtype == bool
    names = r["cables"]
    slack_seen = 0
    for k in range(n):
        for j in range(d):
            c = lines[k * d + j]
            assert c["p"] == [float(v) for v in pts[k]] and c["delta_t"] == deltas[j]
            for suffix, key in (("", "approach1"), ("_wrap", "approach1_wrap")):
                a = c[key]
                same(r[f"theta1{suffix}_deg"][k, j], a["theta_deg"])
                same(r[f"tensions{suffix}"][k, j], a["tensions"] or [None] * m)
                same(r[f"lengths{suffix}"][k, j], a["lengths"] or [None] * m)
                same(r[f"residual{suffix}"][k, j], a["residual"])
                assert r[f"taut{suffix}"][k, j] == a["taut"]
                assert r[f"stable{suffix}"][k, j] == a["stable"]
                assert r[f"equilibria{suffix}"][k, j] == len(a["equilibria"])
                slack = [names[i] for i in range(m) if r[f"slack{suffix}"][k, j, i]]
                assert slack == a["slack"]
                slack_seen += bool(slack)
            a2 = c["approach2"]
            same(r["theta2_deg"][k, j], a2["theta_deg"])
            same(r["icr"][k, j], a2["icr"] or [None, None])
            assert r["roots2"][k, j] == len(a2["roots_deg"])
            same(r["thetan1_deg"][k], c["natural"]["approach1_deg"])
            same(r["thetan2_deg"][k], c["natural"]["approach2_deg"])
            same(r["thetan1_wrap_deg"][k], c["natural"]["approach1_wrap_deg"])
            if deltas[j] != 0.0:
                p = c["parasitic"]
                same(r["thetap1_deg"][k, j], p["approach1_deg"])
                same(r["thetap2_deg"][k, j], p["approach2_deg"])
                same(r["thetap1_wrap_deg"][k, j], p["approach1_wrap_deg"])
            else:
                # The CLI leaves θp out at δt = 0; θm = θn there, so θp is 0 where θ exists.
                want = np.where(np.isnan(r["theta1_deg"][k, j]), np.nan, 0.0)
                same(r["thetap1_deg"][k, j], want)
    # The comparison covered both kinds of pose: taut ones and ones with slack cables.
    assert r["taut"].sum() > 50 and slack_seen > 10
    assert np.isnan(r["theta1_deg"]).any() and not np.isnan(r["theta1_deg"][r["taut"]]).any()


def test_one_contact_model_alone_gives_the_same_numbers(scene):
    pts = scene.via_points
    both = scene.solve(pts, delta_t=20)
    fixed = scene.solve(pts, delta_t=20, contact="fixed")
    wrap = scene.solve(pts, delta_t=20, contact="wrap")
    assert "theta1_wrap_deg" not in fixed and "theta1_deg" not in wrap
    for one in (fixed, wrap):
        for k, v in one.items():
            if isinstance(v, list):  # the cable names, the interference lists
                assert v == both[k], k
            else:
                assert np.array_equal(v, both[k], equal_nan=v.dtype.kind == "f"), k


def test_every_equilibrium_matches_the_cli(cli, tmp_path, scene):
    pts = [[0.0, 1.0], [-1.0, 0.65], [1.0, 0.65]]
    lines = cli_lines(cli, tmp_path, pts, [20.0])
    for p, line in zip(pts, lines):
        for contact, key in (("fixed", "approach1"), ("wrap", "approach1_wrap")):
            eqs = cableloop.equilibria(scene, p, 20.0, contact=contact)
            want = line[key]["equilibria"]
            assert len(eqs) == len(want) >= 2
            for e, w in zip(eqs, want):
                assert e.theta_deg == w["theta_deg"] and e.contact == contact
                assert np.array_equal(e.tensions, w["tensions"])
                assert np.array_equal(e.lengths, w["lengths"])
                assert (e.taut, e.stable, e.hessian_min_eig) == (w["taut"], w["stable"], w["hessian_min_eig"])
            physical = [e for e in eqs if e.physical]
            assert len(physical) == 1 and physical[0].theta_deg == line[key]["theta_deg"]


def test_a_design_change_solves_like_the_cli_on_the_rewritten_file(cli, tmp_path, scene):
    changed = scene.with_design({"loops[0].drum_radius": 0.05, "cables[2].exit": [2.2, 3.1]})
    # The strands' anchors stay on the rim (r from the drum centre), the third exit moved.
    centre = np.array(changed.loops[0]["drum_centre"])
    assert np.allclose(np.linalg.norm(changed.anchors[:2] - centre, axis=1), 0.05)
    assert list(changed.exits[2]) == [2.2, 3.1] and changed.design["loops[0].drum_radius"] == 0.05
    assert "# " in changed.toml  # the comments of the file are kept
    path = tmp_path / "changed.toml"
    path.write_text(changed.toml)
    line = json.loads(cli("solve", path, "--at", "0,1", "--delta-t", "20").stdout)
    r = changed.solve([[0.0, 1.0]], delta_t=20)
    same(r["theta1_deg"][0, 0], line["approach1"]["theta_deg"])
    same(r["theta1_wrap_deg"][0, 0], line["approach1_wrap"]["theta_deg"])
    # and the change mattered: a larger drum tilts the MP more than the original one.
    before = scene.solve([[0.0, 1.0]], delta_t=20)["thetap1_wrap_deg"][0, 0]
    assert r["thetap1_wrap_deg"][0, 0] > 1.3 * before


def test_the_gil_is_released_during_a_long_solve(scene):
    """A Python thread keeps running while 100,000 points are solved."""
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(-1.2, 1.2, 100_000), rng.uniform(0.2, 1.8, 100_000)])
    ticks = []
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    started = time.perf_counter()
    t = threading.Thread(target=counter)
    t.start()
    r = scene.solve(pts, delta_t=20)
    ended = time.perf_counter()
    stop.set()
    t.join()
    assert r["theta1_deg"].shape == (100_000, 1)
    during = [x for x in ticks if started < x < ended]
    # With the GIL held, the thread would not run at all until the solve returned; released,
    # it ticks about every millisecond. Ask for a tick in at least a tenth of the solve's ms.
    assert len(during) > 0.1 * (ended - started) * 1000, (len(during), ended - started)


def test_planar_pulleys_match_the_cli(cli):
    """The paper's robot with 10 mm pulleys: `pulley_exit` (N, D, m, 2) and `pulley_wrap_deg`
    (N, D, m) as the JSON's `pulleys` of the physical equilibrium, lengths from D over the
    pulley, both contact models; Approach 2 (fixed exits) stays NaN."""
    path = SCENE.parent / "cirp2018_pulleys.toml"
    scene = cableloop.Scene.load(path)
    pts = scene.via_points
    r = scene.solve(pts, delta_t=[0.0, 20.0])
    for k, p in enumerate(pts):
        for j, d in enumerate([0.0, 20.0]):
            (line,) = [json.loads(x) for x in cli(
                "solve", path, f"--at={float(p[0])!r},{float(p[1])!r}", f"--delta-t={d}"
            ).stdout.splitlines()]
            for suffix, key in (("", "approach1"), ("_wrap", "approach1_wrap")):
                a = line[key]
                if a["theta_deg"] is None:
                    assert np.all(np.isnan(r[f"pulley_wrap_deg{suffix}"][k, j]))
                    continue
                same(r[f"lengths{suffix}"][k, j], a["lengths"])
                for i, q in enumerate(a["pulleys"]):
                    same(r[f"pulley_exit{suffix}"][k, j, i], q["exit"])
                    same(r[f"pulley_wrap_deg{suffix}"][k, j, i], q["wrap_deg"])
    assert np.all(np.isnan(r["theta2_deg"]))
