"""What a notebook needs of a long call: Ctrl-C raises KeyboardInterrupt within a second
(the work stops, no panic), progress reaches Python (tqdm's bar, off with progress=False),
and a map comes shaped as its grid with the grid's axes."""

import os
import signal
import sys
import threading
import time
import types

import numpy as np
import pytest

import cableloop

from conftest import SCENE


@pytest.fixture()
def scene():
    return cableloop.Scene.load(SCENE)


@pytest.fixture()
def python_sigint():
    """Python's own SIGINT handler, as a notebook's kernel or a terminal has it: a process
    started in the background (a CI job) inherits SIGINT ignored, and Python leaves it so."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def interrupt_after(seconds):
    """Sends this process SIGINT (what Ctrl-C sends) after `seconds`; returns when it was sent."""
    sent = {}

    def fire():
        sent["at"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    threading.Timer(seconds, fire).start()
    return sent


@pytest.mark.parametrize(
    "call",
    [
        # 1000 × 1000 with Approach 1: ~13 s uninterrupted.
        lambda s: s.map(grid=(1000, 1000), delta_t=20.0),
        lambda s: s.map(grid=(1000, 1000), delta_t=20.0, approach2_only=True, out=None),
        lambda s: s.solve(np.tile([[0.0, 1.0]], (400_000, 1))),
        lambda s: s.run(),
        lambda s: s.optimize(),
        lambda s: s.compensate(),
    ],
    ids=["map", "map_a2", "solve", "run", "optimize", "compensate"],
)
def test_ctrl_c_raises_keyboard_interrupt_within_a_second(scene, call, python_sigint):
    sent = interrupt_after(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        call(scene)
    assert "at" in sent, "the call ended before the signal: make it longer"
    assert time.monotonic() - sent["at"] < 1.0
    # The work has stopped: the next call runs at once, and a panic would have raised instead.
    assert time.monotonic() - start < 2.0
    assert scene.solve([[0.0, 1.0]], delta_t=0.0)["taut"].all()


class FakeBar:
    """Stands in for tqdm.auto.tqdm and records what it is told."""

    made = []

    def __init__(self, total=None, desc=None, delay=None, leave=None):
        self.total, self.desc, self.delay, self.updates, self.closed = total, desc, delay, [], False
        FakeBar.made.append(self)

    def update(self, n):
        self.updates.append(n)

    def close(self):
        self.closed = True


@pytest.fixture()
def fake_tqdm(monkeypatch):
    FakeBar.made = []
    module = types.ModuleType("tqdm.auto")
    module.tqdm = FakeBar
    monkeypatch.setitem(sys.modules, "tqdm", types.ModuleType("tqdm"))
    monkeypatch.setitem(sys.modules, "tqdm.auto", module)
    return FakeBar


@pytest.mark.parametrize(
    "call",
    [
        lambda s: s.map(grid=(1000, 1000), delta_t=20.0),
        lambda s: s.solve(np.tile([[0.0, 1.0]], (400_000, 1))),
        lambda s: s.run(),
    ],
    ids=["map", "solve", "run"],
)
def test_ctrl_c_raises_through_a_progress_bar(scene, call, python_sigint, fake_tqdm):
    """With a bar (a notebook has tqdm), Python code runs on the calling thread between the
    checks for signals, and Ctrl-C's KeyboardInterrupt may be raised inside the bar's update:
    it must still reach the caller (it was once swallowed with the bar's own errors)."""
    sent = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        call(scene)
    assert "at" in sent, "the call ended before the signal: make it longer"
    assert time.monotonic() - sent["at"] < 1.0
    assert fake_tqdm.made and sum(fake_tqdm.made[-1].updates) > 0, "no bar was updated"


def test_progress_goes_to_a_tqdm_bar_and_is_counted_to_the_end(scene, fake_tqdm):
    r = scene.run(sim=True)
    (bar,) = fake_tqdm.made
    # One unit per settled pose: the 1,540 poses of the default study, every one counted.
    assert bar.desc == "simulation" and bar.total == 1540 and bar.delay == 1.0
    assert sum(bar.updates) == bar.total and bar.closed
    assert len(r["results"]["s"]) > 1000
    m = scene.map(grid=(20, 15), delta_t=20.0)
    assert fake_tqdm.made[-1].total == 15 and sum(fake_tqdm.made[-1].updates) == 15


def test_progress_false_makes_no_bar(scene, fake_tqdm):
    scene.map(grid=(20, 15), delta_t=20.0, progress=False)
    scene.solve([[0.0, 1.0]] * 10, progress=False)
    assert fake_tqdm.made == []


def test_without_tqdm_a_call_runs_silently(scene, monkeypatch):
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    assert scene.map(grid=(5, 4), delta_t=20.0)["grid"] == (5, 4)


def test_a_map_is_shaped_as_its_grid(scene):
    r = scene.map(grid=(7, 5), delta_t=[5.0, 20.0], region=(-1.0, 1.0, 0.0, 1.5))
    m, axes = r["map"], r["axes"]
    assert all(v.shape == (5, 7, 2) for v in m.values())
    assert np.allclose(axes["x"], np.linspace(-1.0, 1.0, 7), rtol=0, atol=1e-15)
    assert np.allclose(axes["y"], np.linspace(0.0, 1.5, 5), rtol=0, atol=1e-15)
    assert axes["delta_t"].tolist() == [5.0, 20.0]
    # Index [j, i, k] is the cell at (x_i, y_j) and δt_k.
    assert np.array_equal(m["x"], np.broadcast_to(axes["x"][None, :, None], (5, 7, 2)))
    assert np.array_equal(m["y"], np.broadcast_to(axes["y"][:, None, None], (5, 7, 2)))
    assert np.array_equal(m["delta_t"], np.broadcast_to(axes["delta_t"], (5, 7, 2)))
    # The cell at (x_3, y_3) solved alone: the same θp.
    one = scene.solve([[axes["x"][3], axes["y"][3]]], delta_t=[5.0, 20.0])
    assert np.array_equal(m["thetap1_deg"][3, 3], one["thetap1_deg"][0], equal_nan=True)
    assert m["capacity_limit"].dtype == object
