"""Bad input: a clear exception naming the field or the argument, never a crash or a NaN."""

import math

import numpy as np
import pytest

import cableloop

from conftest import SCENE

TEXT = SCENE.read_text()


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("mass = ", "mass = -", "platform.mass"),
        ("[[cables]]", "[[cables]]\nbogus = 1", "cables[0]"),
        ("drum_radius = ", "drum_radius = -", "loops[0].drum_radius"),
        ("[platform]", "[platform]\nname = [", "line"),
    ],
)
def test_a_bad_scene_raises_scene_error_naming_the_field(old, new, field, cli, tmp_path):
    assert old in TEXT
    text = TEXT.replace(old, new, 1)
    with pytest.raises(cableloop.SceneError) as e:
        cableloop.Scene.from_toml(text, "bad.toml")
    assert isinstance(e.value, ValueError)
    assert e.value.field.startswith(field) and e.value.file == "bad.toml" and e.value.problem
    # The same message as the CLI's, which exits with status 2.
    path = tmp_path / "bad.toml"
    path.write_text(text)
    p = cli("solve", path, "--at", "0,1", check=False)
    assert p.returncode == 2
    assert str(e.value).split(": ", 1)[1] in p.stderr


def test_a_missing_file_is_a_file_not_found_error():
    """As Python's own `open`: an OSError subclass with the errno and the file name (a bad
    scene stays a SceneError, above)."""
    with pytest.raises(FileNotFoundError) as e:
        cableloop.Scene.load("no/such/scene.toml")
    assert e.value.errno == 2 and e.value.filename == "no/such/scene.toml"
    assert str(e.value) == "[Errno 2] No such file or directory: 'no/such/scene.toml'"
    assert not isinstance(e.value, cableloop.SceneError)


@pytest.mark.parametrize(
    "points, message",
    [
        ([[0.0, math.nan]], r"points\[0\]"),
        ([[0.0, 1.0], [math.inf, 1.0]], r"points\[1\]"),
        (np.zeros((3, 3)), "shape"),
        ([1.0, 2.0], "shape"),
        ([["a", "b"]], "numbers"),
    ],
)
def test_bad_points_are_refused(scene, points, message):
    with pytest.raises(cableloop.InputError, match=message):
        scene.solve(points)


def test_bad_arguments_are_refused(scene):
    with pytest.raises(ValueError, match="delta_t"):
        scene.solve([[0, 1]], delta_t=math.nan)
    with pytest.raises(ValueError, match="contact"):
        scene.solve([[0, 1]], contact="glued")
    with pytest.raises(ValueError, match="p:"):
        cableloop.equilibria(scene, [0, 1, 2])
    with pytest.raises(ValueError, match="not a design parameter"):
        scene.with_design({"platform.mass": 3.0})
    with pytest.raises(ValueError, match="takes 2"):
        scene.with_design({"platform.com": 3.0})
    with pytest.raises(ValueError, match="grid"):
        scene.map(grid=(1, 5))
    with pytest.raises(ValueError, match="region"):
        scene.map(region=(1, 0, 0, 1))
    with pytest.raises(ValueError, match="duration"):
        scene.simulate(duration=-1)


def test_a_design_that_breaks_a_rule_raises_scene_error(scene):
    # A drum radius larger than the strands' spacing allows is refused by the scene's rules.
    with pytest.raises(cableloop.SceneError) as e:
        scene.with_design({"loops[0].drum_radius": -0.01})
    assert "drum_radius" in e.value.field


def test_a_scene_without_mechanism_cannot_simulate():
    # The default scene without [mechanism] (and the [interference] shapes on its parts).
    bare = TEXT[: TEXT.index("[mechanism]")] + TEXT[TEXT.index("[simulation]") :]
    s = cableloop.Scene.from_toml(bare)
    assert not s.has_mechanism
    with pytest.raises(cableloop.InputError, match="mechanism"):
        s.compensate()
    with pytest.raises(cableloop.InputError, match="mechanism"):
        s.simulate()
    r = s.run()
    assert "theta_sim_deg" not in r["results"] and any("mechanism" in n for n in r["notes"])
