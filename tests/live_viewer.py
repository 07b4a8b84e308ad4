#!/usr/bin/env python3
"""Streams cableloop's recordings live, as `--connect` does for a user's viewer, to a headless
Rerun server that saves what it receives (`rerun --port P --save FILE`), and checks that FILE
holds every series of the .rrd file the same command wrote: entity by entity, component by
component, time by time, value for value (rerun-sdk, the version pinned in the README).

    python tests/live_viewer.py CABLELOOP_BIN RERUN_BIN WORK_DIR

Runs `run`, `simulate` and `map`, on a planar scene and a spatial one (short runs, small
grids). Also checks that `--connect` to a port where nothing listens fails naming it (exit 1)
with the file still written, and that `--spawn` without `rerun` on PATH exits 2 before the
work. Exits non-zero, naming the command and the series, on any mismatch.
"""
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

from rerun.experimental import RrdReader

# Components that say when a row was logged, not what: they differ between two streams.
VOLATILE = {"rerun.controls.RowId", "log_time", "log_tick", "RecordingInfo:start_time"}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(port: int, seconds: float = 30.0) -> None:
    start = time.time()
    while time.time() - start < seconds:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    sys.exit(f"rerun did not listen on port {port} within {seconds} s")


def rows(rrd: Path) -> dict:
    """{(entity, component): {time: value}} of the recording's data (not the blueprint):
    `time` the row's timeline values (None for a static row), `value` the component's
    cell as Python values."""
    out = {}
    for chunk in RrdReader(str(rrd)).stream().collect().stream():
        batch = chunk.to_record_batch()
        names = batch.schema.names
        timelines = [n for n in names if ":" not in n and n not in VOLATILE]
        components = [n for n in names if ":" in n and n not in VOLATILE]
        times = [batch.column(names.index(t)).to_pylist() for t in timelines]
        for comp in components:
            values = batch.column(names.index(comp)).to_pylist()
            cells = out.setdefault((str(chunk.entity_path), comp), {})
            for k, v in enumerate(values):
                key = None if chunk.is_static else tuple(str(t[k]) for t in times)
                cells[key] = v
    return out


def compare(what: str, live: Path, file: Path) -> None:
    a, b = rows(live), rows(file)
    if set(a) != set(b):
        only_live = sorted(set(a) - set(b))[:5]
        only_file = sorted(set(b) - set(a))[:5]
        sys.exit(f"{what}: the live stream and the file hold other series "
                 f"(only live: {only_live}; only in the file: {only_file})")
    values = 0
    for key in sorted(b):
        if a[key] != b[key]:
            diff = [t for t in b[key] if a[key].get(t) != b[key][t]][:3]
            sys.exit(f"{what} {key}: the live stream differs from the file at {diff}")
        values += len(b[key])
    if len(b) < 5:
        sys.exit(f"{what}: only {len(b)} series: nothing to compare")
    print(f"ok {what}: {len(b)} series, {values} values, the same in the live stream and the file")


def live(cableloop: str, rerun: str, work: Path, name: str, args: list, rrd: str) -> None:
    port = free_port()
    saved = work / f"{name}.live.rrd"
    out = work / name
    server = subprocess.Popen([rerun, "--port", str(port), "--save", str(saved)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for(port)
        url = f"rerun+http://127.0.0.1:{port}/proxy"
        subprocess.run([cableloop, *args, "--out", str(out), f"--connect={url}"],
                       check=True, stdout=subprocess.DEVNULL)
        # The command has flushed its stream before it exits, but the server may still be
        # writing what it received: stop it once --save's file has stopped growing (0.5 s
        # unchanged, at most 15 s). Terminating at once lost the last chunks of one run in CI.
        settled_since, last = time.monotonic(), -1
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline:
            size = saved.stat().st_size if saved.exists() else -1
            if size != last:
                settled_since, last = time.monotonic(), size
            elif time.monotonic() - settled_since >= 0.5:
                break
            time.sleep(0.1)
    finally:
        server.terminate()
        server.wait(timeout=30)
    compare(name, saved, out / rrd)


def main() -> None:
    cableloop, rerun, work = sys.argv[1], sys.argv[2], Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    planar, spatial = "scenes/cirp2018.toml", "scenes/grab33_loop.toml"
    live(cableloop, rerun, work, "run", ["run", planar], "recording.rrd")
    live(cableloop, rerun, work, "simulate", ["simulate", planar],
         "dynamic.rrd")
    live(cableloop, rerun, work, "map", ["map", planar, "--grid", "30,20"], "map.rrd")
    live(cableloop, rerun, work, "run3", ["run", spatial], "recording.rrd")
    live(cableloop, rerun, work, "simulate3", ["simulate", spatial, "--duration", "2"],
         "dynamic.rrd")
    live(cableloop, rerun, work, "map3", ["map", spatial, "--grid", "5,4,1"], "map.rrd")

    # Nothing listening: the file is written, the stream fails naming the address (exit 1).
    port = free_port()
    out = work / "nobody"
    r = subprocess.run([cableloop, "run", planar, "--no-sim", "--out", str(out),
                        f"--connect=rerun+http://127.0.0.1:{port}/proxy"],
                       capture_output=True, text=True)
    if r.returncode != 1 or f"127.0.0.1:{port}" not in r.stderr:
        sys.exit(f"--connect to nothing: exit {r.returncode}, stderr {r.stderr!r}")
    if not (out / "recording.rrd").is_file():
        sys.exit("--connect to nothing: recording.rrd was not written")
    print(f"ok --connect to nothing: exit 1, {r.stderr.strip()!r}")

    # No `rerun` on PATH: --spawn says so before the work, exit 2, nothing written.
    out = work / "nospawn"
    env = dict(os.environ, PATH="/nonexistent")
    r = subprocess.run([cableloop, "run", planar, "--out", str(out), "--spawn"],
                       capture_output=True, text=True, env=env)
    if r.returncode != 2 or "rerun-sdk==0.36.3" not in r.stderr or out.exists():
        sys.exit(f"--spawn without rerun: exit {r.returncode}, stderr {r.stderr!r}")
    print(f"ok --spawn without rerun: exit 2, {r.stderr.strip()!r}")


if __name__ == "__main__":
    main()
