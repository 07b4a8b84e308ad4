"""Type stubs of the extension module (see each method's docstring for units and frames)."""

from os import PathLike
from typing import Any, Literal, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

Contact = Literal["fixed", "wrap"]
Loads = Union[float, Sequence[Union[float, Sequence[float]]], None]
"""A δt [N], or a sequence of them; on a spatial robot with several loops an item may be one δt per loop."""
Dir = Union[str, PathLike[str], None]
# A running Rerun viewer to stream the recording to: True for rerun+http://127.0.0.1:9876/proxy
# (the viewer's local address), or its URL.
Connect = Union[bool, str, None]

class Error(RuntimeError):
    """The work failed: the simulation diverged, a file could not be written, no feasible design."""

class InputError(ValueError):
    """Bad input: arguments, an unsupported robot, a scene without what a study needs."""

class SceneError(InputError):
    """A scene that does not validate."""
    file: str
    field: str
    """Dotted path of the offending field (``platform.mass``, ``cables[2].exit``)."""
    problem: str

class Equilibrium:
    """One equilibrium of the MP at a given P and δt (Approach 1)."""
    theta_deg: float
    """Orientation θ of the MP in (−180, 180] [deg]."""
    tensions: npt.NDArray[np.float64]
    """Cable tensions in scene order [N] (a slack cable's is ≤ 0)."""
    lengths: npt.NDArray[np.float64]
    """Straight cable lengths [m] (a strand on the drum: its free segment)."""
    residual: float
    """‖W t + w_e‖ of Eq. (11)."""
    taut: bool
    stable: bool
    hessian_min_eig: float
    physical: bool
    """Taut, stable and on the branch followed from θ = 0 at δt = 0."""
    slack: list[str]
    contact: Contact

class Scene:
    """A validated scene; immutable (``with_design`` returns a new one)."""
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Scene: ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Scene: ...
    @property
    def toml(self) -> str: ...
    @property
    def file(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    @property
    def dimension(self) -> Literal[2, 3]:
        """2 for a planar scene, 3 for a spatial one (points then have three coordinates)."""
    @property
    def name(self) -> str: ...
    @property
    def robot_class(self) -> Literal["under-constrained", "determined", "redundant"]:
        """From the cables and loops; only ``under-constrained`` robots take the studies
        (``cableloop solve`` gives a redundant robot's tension distribution)."""
    @property
    def cables(self) -> list[str]: ...
    @property
    def mass(self) -> float:
        """[kg]"""
    @property
    def gravity(self) -> tuple[float, ...]:
        """Frame b [m/s²]."""
    @property
    def com(self) -> tuple[float, ...]:
        """Centre of mass H, frame p [m]."""
    @property
    def exits(self) -> npt.NDArray[np.float64]:
        """(m, 2) cable exits A_i, frame b [m]; (m, 3) on a spatial scene."""
    @property
    def anchors(self) -> npt.NDArray[np.float64]:
        """(m, 2) cable anchors B_i, frame p [m]; (m, 3) on a spatial scene."""
    @property
    def loops(self) -> list[dict[str, Any]]: ...
    @property
    def via_points(self) -> npt.NDArray[np.float64]:
        """(k, 2) via points, frame b [m]; (k, 3) on a spatial scene."""
    @property
    def via_names(self) -> list[str]: ...
    @property
    def delta_t(self) -> list[Union[float, list[float]]]:
        """The study's loads [N]: a δt for every loop, or a list of one δt per loop."""
    @property
    def contact(self) -> Contact: ...
    @property
    def has_mechanism(self) -> bool: ...
    @property
    def design(self) -> dict[str, Union[float, list[float]]]: ...
    def with_design(self, changes: Mapping[str, Union[float, Sequence[float]]]) -> Scene: ...
    def solve(
        self,
        points: npt.ArrayLike,
        delta_t: Loads = None,
        contact: Optional[Literal["fixed", "wrap", "both"]] = None,
        progress: bool = True,
        rpy_deg: Optional[Sequence[float]] = None,
    ) -> dict[str, Any]:
        """Arrays (N, D), (N, D, m), (N,) … named like the CLI's columns; points (N, 3) and
        the JSON's orientation arrays (rpy_deg, quaternion, …) on a spatial scene, with its
        [interference] also `interference` (N × D nested lists of pairs, None without an
        equilibrium); on a determined or redundant robot the held pose's (winch_lengths,
        distribution_minimum_norm, distribution_closed_form, tilt_deg, …) at the desired
        orientation `rpy_deg` [deg] (default level); see help()."""
    def modes(
        self,
        points: npt.ArrayLike,
        delta_t: Loads = None,
        contact: Optional[Contact] = None,
        progress: bool = True,
    ) -> dict[str, Any]:
        """frequencies_hz, damping_ratios (N, D, n), modes (N, D, n, n), coordinates; see help()."""
    def run(
        self,
        out: Dir = None,
        sim: bool = True,
        contact: Optional[Contact] = None,
        rrd: bool = True,
        connect: Connect = None,
        spawn: bool = False,
        progress: bool = True,
    ) -> dict[str, Any]: ...
    def simulate(
        self,
        out: Dir = None,
        contact: Optional[Contact] = None,
        duration: Optional[float] = None,
        rrd: bool = True,
        connect: Connect = None,
        spawn: bool = False,
        progress: bool = True,
        delta_t: Union[float, Sequence[float], None] = None,
    ) -> dict[str, Any]:
        """`delta_t` overrides dynamic.delta_t (one per loop on a spatial robot with several)."""
    def map(
        self,
        region: Optional[Sequence[float]] = None,
        grid: Optional[Sequence[int]] = None,
        delta_t: Loads = None,
        approach2_only: bool = False,
        contact: Optional[Contact] = None,
        out: Dir = None,
        rrd: bool = True,
        connect: Connect = None,
        spawn: bool = False,
        progress: bool = True,
    ) -> dict[str, Any]:
        """`map`: columns shaped (ny, nx, D) as the grid; `axes`: its x, y, delta_t."""
    def compensate(
        self, out: Dir = None, contact: Optional[Contact] = None, progress: bool = True
    ) -> dict[str, Any]: ...
    def optimize(
        self,
        out: Dir = None,
        sim: bool = True,
        contact: Optional[Contact] = None,
        progress: bool = True,
    ) -> dict[str, Any]: ...

def equilibria(
    scene: Scene,
    p: Sequence[float],
    delta_t: float = 0.0,
    contact: Optional[Contact] = None,
) -> list[Equilibrium]: ...
def rust_solve_seconds(scene: Scene, points: npt.ArrayLike, delta_t: Loads = None) -> float:
    """The Rust library's own time for Scene.solve's work (benchmark)."""
