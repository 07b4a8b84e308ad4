"""Fixtures: the repository's default scene and the `cableloop` CLI built from the same crate
(`CABLELOOP_BIN`, default `target/release/cableloop`), whose output every test compares with."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "cirp2018.toml"


@pytest.fixture(scope="session")
def cli():
    exe = pathlib.Path(os.environ.get("CABLELOOP_BIN", ROOT / "target" / "release" / "cableloop"))
    if not exe.exists():
        pytest.fail(f"{exe} not found: build it with `cargo build --release` (or set CABLELOOP_BIN)")

    def run(*args, check=True):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=ROOT)
        if check and p.returncode not in (0, 3):
            raise AssertionError(f"cableloop {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def scene():
    import cableloop

    return cableloop.Scene.load(SCENE)


@pytest.fixture(scope="session")
def keep_rrd():
    """Copies a recording the package wrote to `$CABLELOOP_KEEP_RRD/py_<name>` (the CI then
    runs `rerun rrd verify` on it, as on the CLI's); a no-op without that variable."""
    import shutil

    keep = os.environ.get("CABLELOOP_KEEP_RRD")

    def copy(path):
        path = pathlib.Path(path)
        assert path.stat().st_size > 1000, path
        if keep:
            pathlib.Path(keep).mkdir(parents=True, exist_ok=True)
            shutil.copy(path, pathlib.Path(keep) / f"py_{path.name}")

    return copy
