"""pathfollow: move and orient an object along a uniform cubic B-spline.

Paths (``Path``), the five orientation methods (``Path.orient`` and its ``Frames``), the
comparison of the methods, and models (``read_model``), numpy arrays in and out. The
numbers are the ``pathfollow`` binary's, to the bit.

Conventions: right-handed coordinates; the model's nose along +Z and its up along +Y; an
orientation is the rotation that takes the model's own coordinates to the world;
quaternions are ``x, y, z, w`` (glTF's and SciPy's order).
"""

from os import PathLike
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
METHODS: list[str]
"""The methods' names: ``axis-angle``, ``frenet``, ``rmf``, ``world-up``, ``banked``."""

Numbers = Union[float, Sequence[float], npt.ArrayLike]
FilePath = Union[str, PathLike[str]]

class InputError(ValueError):
    """A file that is not what it should be; the message names the file and the line."""

class Path:
    """A path: the curve of control points (a uniform cubic B-spline, open or closed), its
    arc length and its tilt. ``u`` runs from 0 to ``u_max`` (the number of segments)."""

    def __init__(
        self,
        points: npt.ArrayLike,
        closed: bool = False,
        tilt: Optional[npt.ArrayLike] = None,
    ) -> None:
        """From an ``(n, 3)`` array of control points (4 at least open, 3 closed) and, where
        given, one tilt in degrees a point."""
    @staticmethod
    def read(
        file: FilePath, closed: bool = False, through: bool = False, no_tilt: bool = False
    ) -> Path:
        """Reads a control-point file as every pathfollow command does; raises
        ``InputError`` naming the file and the line."""
    @staticmethod
    def spiral(closed: bool = False) -> Path:
        """The assignment's spiral (12 control points)."""
    def __len__(self) -> int:
        """The number of control points."""
    @property
    def segments(self) -> int: ...
    @property
    def u_max(self) -> float: ...
    @property
    def length(self) -> float:
        """The whole arc length, path units."""
    @property
    def closed(self) -> bool: ...
    @property
    def name(self) -> str: ...
    @property
    def control_points(self) -> npt.NDArray[np.float64]:
        """``(n, 3)``."""
    @property
    def tilt(self) -> Optional[npt.NDArray[np.float64]]:
        """Degrees, one a control point, or ``None``."""
    def positions(self, u: Numbers) -> Any:
        """The curve's points at ``u``: the shape of ``u``, then 3."""
    def derivatives(self, u: Numbers) -> Tuple[Any, Any]:
        """``(p', p'')`` at ``u``, each the shape of ``u``, then 3."""
    def s_of_u(self, u: Numbers) -> Any:
        """Arc length from the start to ``u`` (the shape of ``u``)."""
    def u_of_s(self, s: Numbers) -> Any:
        """The ``u`` at arc length ``s`` (the shape of ``s``)."""
    def parameters(
        self,
        *,
        count: Optional[int] = None,
        per_segment: Optional[int] = None,
        arc_step: Optional[float] = None,
    ) -> npt.NDArray[np.float64]:
        """``u`` along the path as ``pathfollow sample`` spaces its rows (10 a segment by
        default)."""
    def orient(
        self,
        u: Numbers,
        method: str = "rmf",
        *,
        forward: str = "+z",
        up: str = "+y",
        world_up: str = "+y",
        speed: Optional[float] = None,
        gravity: float = 9.81,
        max_roll_deg: float = 60.0,
        smoothing: float = 0.5,
    ) -> Frames:
        """The model's orientation at ``u`` by ``method`` (one of ``METHODS``)."""
    def compare(
        self,
        per_segment: int = 10,
        *,
        flip_threshold_deg: Optional[float] = None,
        flip_window: Optional[float] = None,
    ) -> dict[str, Any]:
        """What ``pathfollow compare --format json`` says of this path."""
    def compare_keys(self, keys: int, *, seq: str = "YXZ") -> dict[str, Any]:
        """What ``pathfollow compare --keys K --euler SEQ --format json`` says."""

    def export(
        self,
        file: FilePath,
        *,
        model: Optional[FilePath] = None,
        methods: Optional[Sequence[str]] = None,
        duration: float = 10.0,
        fps: float = 30.0,
        with_path: bool = False,
        tolerance_deg: Optional[float] = None,
        model_size: float = 0.14,
    ) -> None:
        """Writes the animation as glTF 2.0 (.glb or .gltf): ``pathfollow export``'s bytes."""

class Frames:
    """Orientations along a path, in the shape the parameters were asked in."""

    def __len__(self) -> int: ...
    @property
    def method(self) -> str: ...
    @property
    def quaternions(self) -> Any:
        """``x, y, z, w``: the shape asked, then 4."""
    @property
    def matrices(self) -> Any:
        """Row-major rotation matrices: the shape asked, then ``3 x 3``."""
    @property
    def fell_back(self) -> Any:
        """Where the method's own rule did not apply (bool, the shape asked)."""
    def euler(self, seq: str = "YXZ") -> Tuple[Any, Any]:
        """``(angles in degrees, gimbal_lock)``: the shape asked then 3, and the shape
        asked."""
    def axis_angle(self) -> Tuple[Any, Any]:
        """``(angle in degrees, unit axis)``: the assignment's ``glRotatef`` arguments."""

def read_model(file: FilePath) -> dict[str, Any]:
    """A model's ``vertices``, ``triangles``, ``normals``, ``colors`` (or ``None``) and
    ``notes``, as pathfollow reads it (OBJ, STL, glTF, GLB)."""
