"""Checks of what the 3-D view is given, made before any scene is built or file written.

A result drawn in 3-D comes from a file that may have been edited or damaged, so everything
the scene reads is checked here first: the plant's description in the metadata (a dict with
a URDF file name, locked joints as name -> number), one finite row per frame of ``q``,
``ee_position`` and ``external_wrench``, the walls (a name, a point and a non-zero normal of
three finite numbers each), and the animation's frame rate and length. The page's path, the
``package://`` folders and a Meshcat server's address are checked too: a server must be on
this machine (127.0.0.1 or localhost) and answer within :data:`CONNECT_TIMEOUT` seconds, so
that a wrong port fails at once instead of waiting for ever.
"""

from __future__ import annotations

import math
import os
import socket
from collections.abc import Sequence
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import numpy as np

from puma_control.errors import InvalidInputError, MissingDependencyError, UnsupportedOperationError

MAX_FRAMES = 20_000
"""Most frames an animation may have (about 11 minutes at 30 frames per second): each frame
is a set of transforms in the page, so a mistyped ``fps`` would otherwise build gigabytes."""

CONNECT_TIMEOUT = 2.0
"""How long a Meshcat server's ZeroMQ port may take to accept a connection, in [s]."""

LOOPBACK_HOSTS = ("127.0.0.1", "localhost")
"""The hosts a viewer connects to: Meshcat servers listen on this machine only."""


def _fail(problem: str, remedy: str) -> InvalidInputError:
    return InvalidInputError(f"{problem}; {remedy}")


def plant_description(metadata: Any) -> dict[str, Any]:
    """The checked ``metadata["plant"]`` of a result: its URDF file, locked joints and frame.

    Args:
        metadata: The result's metadata.

    Raises:
        UnsupportedOperationError: The metadata names no URDF file.
        InvalidInputError: ``plant`` is not a dict, or its URDF, locked joints or frame are of
            the wrong type.
    """
    plant = metadata.get("plant", {}) if isinstance(metadata, dict) else None
    again = "pass a result written by the Simulator, or draw it with MeshcatViewer(plant_model).show_result(result)"
    if not isinstance(plant, dict):
        raise _fail(f"the result's metadata 'plant' is a {type(plant).__name__}, not a dict", again)
    urdf = plant.get("urdf")
    if not urdf:
        raise UnsupportedOperationError(
            "the result's metadata names no URDF file, so its robot cannot be drawn; "
            "draw it with MeshcatViewer(plant_model).show_result(result) and the plant's model"
        )
    if not isinstance(urdf, str):
        raise _fail(f"the result's plant URDF is {urdf!r}, not a file name", again)
    locked = plant.get("locked_joints") or {}
    if not isinstance(locked, dict) or not all(
        isinstance(name, str) and isinstance(value, int | float) and math.isfinite(value)
        for name, value in locked.items()
    ):
        raise _fail(f"the result's locked joints {locked!r} are not joint name -> finite position", again)
    frame = plant.get("ee_frame")
    if frame is not None and not isinstance(frame, str):
        raise _fail(f"the result's end-effector frame {frame!r} is not a frame name", again)
    return {"urdf": urdf, "locked_joints": locked or None, "ee_frame": frame}


def _finite_rows(name: str, array: np.ndarray) -> None:
    bad = np.flatnonzero(~np.isfinite(array.reshape(len(array), -1)).all(axis=1))
    if len(bad):
        raise _fail(
            f"the result's {name} has NaN or inf at rows {bad[:10].tolist()} (t index)",
            "pass a result whose drawn arrays are finite (a run keeps only finite rows, so the file was changed)",
        )


def check_result_for_view(result: Any, nq: int) -> None:
    """Check that ``result`` can be drawn by a viewer of a robot with ``nq`` joint positions.

    Args:
        result: The :class:`~puma_control.simulation.result.SimulationResult`.
        nq: The viewer's robot's number of joint positions.

    Raises:
        InvalidInputError: No row, another number of joints, NaN or inf in ``q``,
            ``ee_position`` or ``external_wrench``, or walls that cannot be drawn.
    """
    if len(result) == 0:
        raise _fail("the result has no row, so there is nothing to draw", "pass a result of at least one step")
    if result.q.shape[1] != nq:
        raise _fail(
            f"the result has {result.q.shape[1]} joint positions but the viewer's robot {nq}",
            "draw it with a viewer of the result's own robot (MeshcatViewer(result_model(result)))",
        )
    for name in ("q", "ee_position", "external_wrench"):
        _finite_rows(name, getattr(result, name))
    walls = result.metadata.get("walls", [])
    if not isinstance(walls, list):
        raise _fail(
            f"the result's walls are a {type(walls).__name__}, not a list", "pass a result written by the Simulator"
        )
    for wall in walls:
        if not isinstance(wall, dict) or not isinstance(wall.get("name"), str):
            raise _fail(f"the result's wall {wall!r} has no name", "pass a result written by the Simulator")
        for key in ("point", "normal"):
            try:
                vector = np.asarray(wall.get(key), dtype=np.float64)
            except (TypeError, ValueError):
                vector = np.zeros(0)
            if vector.shape != (3,) or not np.isfinite(vector).all() or (key == "normal" and not vector.any()):
                raise _fail(
                    f"the result's wall {wall['name']!r} has {key} {wall.get(key)!r}",
                    f"give it a {key} of three finite numbers{' that are not all zero' if key == 'normal' else ''}",
                )


def animation_frames(duration: float, fps: object, speed: object) -> tuple[float, float]:
    """The checked frame rate and playback speed of an animation of ``duration`` seconds.

    Args:
        duration: Simulated time the animation shows, in [s].
        fps: Frames per second.
        speed: Playback speed (1 = real time).

    Raises:
        InvalidInputError: ``fps`` or ``speed`` not a finite number > 0, or more than
            :data:`MAX_FRAMES` frames.
    """
    values = []
    for name, value in (("fps", fps), ("speed", speed)):
        try:
            number = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            number = math.nan
        if not (math.isfinite(number) and number > 0):
            raise _fail(f"{name} is {value!r}", f"pass a finite number > 0 (default {30 if name == 'fps' else 1})")
        values.append(number)
    frames = duration * values[0] / values[1] + 1
    if frames > MAX_FRAMES:
        raise _fail(
            f"{duration:g} s at fps = {values[0]:g} and speed = {values[1]:g} makes {frames:.3g} frames, "
            f"more than {MAX_FRAMES}",
            "lower fps or raise speed",
        )
    return values[0], values[1]


def writable_page(path: object) -> Path:
    """The checked path of a page to write (its folder is created).

    Args:
        path: The file to write.

    Raises:
        InvalidInputError: Not a path, a folder, under a file, or in a folder that cannot be
            written.
    """
    if not isinstance(path, str | os.PathLike) or not str(path):
        raise _fail(f"the page's path is {path!r}", "pass a file name such as 'view.html'")
    page = Path(path)
    if page.is_dir():
        raise _fail(f"the page's path {page} is a folder", "pass a file name inside it, such as 'view.html'")
    try:
        page.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _fail(f"cannot create the page's folder {page.parent}: {exc.strerror}", "pass another path") from None
    if not os.access(page.parent, os.W_OK | os.X_OK) or (page.exists() and not os.access(page, os.W_OK)):
        raise _fail(f"the page {page} cannot be written (no permission)", "pass another path")
    return page


def package_folders(package_dirs: Sequence[str | os.PathLike]) -> list[Path]:
    """The checked folders to look for ``package://`` meshes in.

    Args:
        package_dirs: The folders given.

    Raises:
        InvalidInputError: A string instead of a list, or a folder that does not exist.
    """
    if isinstance(package_dirs, str | bytes | os.PathLike):
        raise _fail(
            f"package_dirs is {package_dirs!r}, one path", f"pass a list of folders, such as [{str(package_dirs)!r}]"
        )
    folders = [Path(folder).expanduser() for folder in package_dirs]
    for folder in folders:
        if not folder.is_dir():
            raise _fail(
                f"the package folder {folder} does not exist", "pass the folder that contains the package folders"
            )
    return folders


def scene_root(root: object) -> str:
    """The checked name of the robot's node in the scene.

    Args:
        root: The name.

    Raises:
        InvalidInputError: Not a non-empty name without ``/``.
    """
    if not isinstance(root, str) or not root or "/" in root:
        raise _fail(f"root is {root!r}", "pass a non-empty node name without '/', such as 'robot'")
    return root


def reachable_zmq_url(url: object) -> str:
    """The checked ZeroMQ address of a running Meshcat server on this machine.

    Args:
        url: ``tcp://127.0.0.1:PORT`` (or ``localhost``).

    Raises:
        InvalidInputError: Another scheme, a host other than this machine, a bad port, or no
            server answering at the port within :data:`CONNECT_TIMEOUT`.
    """
    parts = urlsplit(url) if isinstance(url, str) else None
    try:
        port = parts.port if parts is not None else None
    except ValueError:
        port = None
    if parts is None or parts.scheme != "tcp" or port is None or port == 0:
        raise _fail(
            f"zmq_url {url!r} is not a ZeroMQ address", "pass 'tcp://127.0.0.1:PORT' (meshcat-server prints it)"
        )
    if parts.hostname not in LOOPBACK_HOSTS:
        raise _fail(
            f"zmq_url {url!r} is not on this machine, and Meshcat servers listen on 127.0.0.1 only",
            "pass 'tcp://127.0.0.1:PORT', or MeshcatViewer(model, live=True) to start a server here",
        )
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=CONNECT_TIMEOUT):
            pass
    except OSError as exc:
        raise _fail(
            f"no Meshcat server answers at {url} ({exc.strerror or exc})",
            "start one (meshcat-server) and pass the zmq_url it prints, or use MeshcatViewer(model, live=True)",
        ) from None
    return url  # type: ignore[return-value]


def meshcat_available() -> None:
    """Check that meshcat can be imported (the 3-D view's dependency).

    Raises:
        MissingDependencyError: It cannot.
    """
    try:
        import meshcat  # noqa: F401
        import meshcat.geometry  # noqa: F401
        from pinocchio.visualize import MeshcatVisualizer  # noqa: F401
    except ImportError as exc:
        raise MissingDependencyError(
            f"the 3-D view needs meshcat, which cannot be imported ({exc}); install it: pip install meshcat"
        ) from exc
