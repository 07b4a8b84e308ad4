"""The studies (run, simulate, map, compensate, optimize) against the CLI's files on the default
scene: each column the same numbers as the CLI's CSV to the last printed digit, and with `out`
the same files, byte for byte (recordings: written, and opened by the CI's `rerun rrd verify`
like the CLI's)."""

import csv
import filecmp
import json
import os
import subprocess

import numpy as np
import pytest

import cableloop

from conftest import SCENE


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [list(c) for c in zip(*rows[1:])]


def assert_columns(got, path):
    """Every column of the CSV at `path` equals the array/list `got[name]`: numbers exactly
    (NaN for an empty cell), bools, text."""
    header, cols = read_csv(path)
    assert list(got) == header
    for name, cells in zip(header, cols):
        v = got[name]
        if isinstance(v, list):
            assert v == cells, name
        elif v.dtype == bool:
            assert v.tolist() == [c == "true" for c in cells], name
        else:
            want = np.array([float(c) if c else np.nan for c in cells])
            assert np.array_equal(v.astype(float), want, equal_nan=True), name
    return len(cols[0])


def same_files(a, b, names):
    for n in names:
        assert filecmp.cmp(a / n, b / n, shallow=False), n


@pytest.mark.parametrize("sim", [False, True])
def test_run_matches_the_cli(cli, tmp_path, scene, sim, keep_rrd):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli("run", SCENE, "--out", cli_dir, *([] if sim else ["--no-sim"]))
    r = scene.run(out=py_dir, sim=sim)
    rows = assert_columns(r["results"], cli_dir / "results.csv")
    assert rows == len(r["results"]["s"]) > 1000
    assert ("theta_sim_deg" in r["results"]) == sim
    if sim:
        # The simulation's θ is within 1e-4 deg of Approach 1 where both exist (a physical
        # check beside the CLI comparison: the simulation never reads the analytic answer).
        res = r["results"]
        both = ~np.isnan(res["theta_sim_deg"]) & ~np.isnan(res["theta1_deg"])
        assert both.sum() > 1000
        assert np.max(np.abs(res["theta_sim_deg"][both] - res["theta1_deg"][both])) < 1e-4
    want = json.loads((cli_dir / "summary.json").read_text())
    if sim:  # the wall-clock time of the simulation differs from run to run; the rest may not
        for s in (want, r["summary"]):
            del s["simulation"]["wall_s"], s["simulation"]["steps_per_s"]
    assert r["summary"] == want
    same_files(cli_dir, py_dir, ["results.csv", "fig6_parasitic.png"])
    if not sim:
        same_files(cli_dir, py_dir, ["summary.json", "summary.md"])
    if sim:
        keep_rrd(py_dir / "recording.rrd")
    assert sorted(p.rsplit("/", 1)[1] for p in r["files"]) == sorted(p.name for p in cli_dir.iterdir())


def test_run_without_out_writes_nothing(tmp_path, scene, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = scene.run(sim=False)
    assert r["files"] == [] and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("approach2_only", [False, True])
def test_map_matches_the_cli(cli, tmp_path, scene, approach2_only, keep_rrd):
    args = ["--grid", "31,21", "--delta-t", "20", "--delta-t", "-10", "--region=-1.4,1.4,0.1,1.7"]
    flag = ["--approach2-only"] if approach2_only else []
    cli("map", SCENE, "--out", tmp_path / "cli", *args, *flag, "--contact", "wrap")
    r = scene.map(
        region=(-1.4, 1.4, 0.1, 1.7),
        grid=(31, 21),
        delta_t=[20, -10],
        approach2_only=approach2_only,
        contact="wrap",
        out=tmp_path / "py",
    )
    # The grid-shaped columns (ny, nx, D), flattened in map.csv's order, are the CLI's.
    flat = {k: (v.ravel().tolist() if v.dtype == object else v.ravel()) for k, v in r["map"].items()}
    assert all(v.shape == (21, 31, 2) for v in r["map"].values())
    assert assert_columns(flat, tmp_path / "cli" / "map.csv") == 31 * 21 * 2
    assert "thetap1_wrap_deg" in r["map"] and r["grid"] == (31, 21)
    same_files(tmp_path / "cli", tmp_path / "py", ["map.csv"])
    if not approach2_only:
        keep_rrd(tmp_path / "py" / "map.rrd")


def test_simulate_matches_the_cli(cli, tmp_path, scene, keep_rrd):
    cli("simulate", SCENE, "--out", tmp_path / "cli", "--duration", "2")
    r = scene.simulate(out=tmp_path / "py", duration=2.0)
    assert assert_columns(r["dynamic"], tmp_path / "cli" / "dynamic.csv") > 50
    same_files(tmp_path / "cli", tmp_path / "py", ["dynamic.csv"])
    keep_rrd(tmp_path / "py" / "dynamic.rrd")


def test_compensate_matches_the_cli(cli, tmp_path, scene):
    table = cli("compensate", SCENE, "--out", tmp_path / "cli").stdout
    r = scene.compensate(out=tmp_path / "py")
    assert assert_columns(r["compensation"], tmp_path / "cli" / "compensation.csv") > 10
    assert r["table"].strip() == table.strip()
    same_files(tmp_path / "cli", tmp_path / "py", ["compensation.csv"])


def test_optimize_matches_the_cli(cli, tmp_path, scene):
    cli("optimize", SCENE, "--out", tmp_path / "cli")
    r = scene.optimize(out=tmp_path / "py")
    assert_columns(r["optimize"], tmp_path / "cli" / "optimize.csv")
    assert_columns(r["trace"], tmp_path / "cli" / "optimize_trace.csv")
    same_files(tmp_path / "cli", tmp_path / "py", ["optimized.toml", "optimize.csv", "optimize_trace.csv"])
    # The optimised scene is a Scene, and it is better than the input at the design δt.
    best = r["scene"]
    assert isinstance(best, cableloop.Scene) and best.design != scene.design
    def worst(s):
        res = s.run(sim=False)["results"]
        return np.nanmax(np.abs(res["thetap1_deg"][res["delta_t"] == 20.0]))

    assert worst(best) < worst(scene)


def _free_port():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_recording_streams_to_a_viewer(cli, tmp_path, scene):
    """`connect=` without `out`: the recording goes to a running viewer alone (here a headless
    `rerun --port P --save FILE`, from `$CABLELOOP_RERUN` or PATH) and holds the data of the
    CLI's recording.rrd (`rerun rrd compare`, which tells a `--no-sim` recording apart)."""
    import shutil
    import socket
    import time

    rerun = os.environ.get("CABLELOOP_RERUN") or shutil.which("rerun")
    if rerun is None:
        pytest.skip("no `rerun` (pip install rerun-sdk==0.36.3, or set CABLELOOP_RERUN)")
    cli("run", SCENE, "--out", tmp_path / "cli", "--no-sim")
    cli("run", SCENE, "--out", tmp_path / "sim")
    port, saved = _free_port(), tmp_path / "live.rrd"
    server = subprocess.Popen([rerun, "--port", str(port), "--save", str(saved)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(300):
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.1)
        r = scene.run(sim=False, connect=f"rerun+http://127.0.0.1:{port}/proxy")
        assert r["files"] == []
    finally:
        server.terminate()
        server.wait(timeout=30)

    def same(a, b):
        p = subprocess.run([rerun, "rrd", "compare", "--unordered", str(a), str(b)],
                           capture_output=True)
        return p.returncode == 0

    assert same(saved, tmp_path / "cli" / "recording.rrd")
    assert not same(saved, tmp_path / "sim" / "recording.rrd")


def test_a_viewer_is_named_by_its_url(scene):
    for bad in ["http://127.0.0.1:9876/proxy", 9876]:
        with pytest.raises(cableloop.InputError, match="connect"):
            scene.run(sim=False, connect=bad)
    with pytest.raises(cableloop.InputError, match="connect and spawn"):
        scene.run(sim=False, connect=True, spawn=True)
