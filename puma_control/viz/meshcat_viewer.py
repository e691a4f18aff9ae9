"""A Meshcat 3-D view of a model: in a notebook cell, a saved page, or a live browser tab.

By default the scene is kept in this process (:class:`~puma_control.viz.static_scene.SceneRecorder`):
:meth:`MeshcatViewer.notebook_view` embeds it in a notebook cell and :meth:`MeshcatViewer.save_html`
writes it as one page; neither opens a socket. With ``live=True`` a Meshcat server bound to
127.0.0.1 only (:mod:`puma_control.viz.loopback_server`) serves the scene at :attr:`MeshcatViewer.url`
and a browser tab follows every change. The robot is drawn from the URDF's visual geometry
(primitives or meshes; ``package://`` and relative mesh paths are resolved, see
:mod:`puma_control.viz.mesh_paths`).

    viewer = MeshcatViewer(load_puma())
    viewer.display(q)
    viewer.notebook_view()           # last line of a notebook cell
    viewer.save_html("pose.html")    # a page that opens from the file
"""

from __future__ import annotations

import contextlib
import io
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.errors import InvalidInputError, UnsupportedOperationError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.validation import as_positive_scalar, as_vector
from puma_control.viz.mesh_paths import visual_models
from puma_control.viz.scene_drawing import SceneDrawing
from puma_control.viz.static_scene import SceneRecorder
from puma_control.viz.view_checks import (
    MAX_FRAMES,
    meshcat_available,
    package_folders,
    reachable_zmq_url,
    scene_root,
    writable_page,
)

if TYPE_CHECKING:
    from puma_control.simulation.result import SimulationResult


def _meshcat():
    meshcat_available()
    import meshcat
    import meshcat.geometry
    from pinocchio.visualize import MeshcatVisualizer

    return meshcat, MeshcatVisualizer


class MeshcatViewer(SceneDrawing):
    """Meshcat view of a :class:`PinocchioModel` built from a URDF file.

    Args:
        model: The model to draw (its URDF and locked joints are read from its metadata).
        live: Start a Meshcat server on 127.0.0.1 and print its URL once (default: keep the
            scene in this process; no server).
        zmq_url: Connect to a running Meshcat server at this ZeroMQ address instead.
        package_dirs: Folders that contain the URDF's ``package://`` packages (the folders
            above the URDF file are searched too).
        root: Name of the robot's node in the scene.

    Raises:
        UnsupportedOperationError: The model was not loaded from a URDF file.
        InvalidInputError: A ``zmq_url`` with no Meshcat server of this machine behind it,
            ``package_dirs`` that do not exist, a bad ``root`` (see
            :mod:`puma_control.viz.view_checks`), or a URDF of another size than the model.
        URDFError: The URDF or one of its meshes cannot be read.
        MissingDependencyError: meshcat cannot be imported.
    """

    def __init__(
        self,
        model: PinocchioModel,
        *,
        live: bool = False,
        zmq_url: str | None = None,
        package_dirs: Sequence[str | Path] = (),
        root: str = "robot",
    ) -> None:
        meshcat, visualizer_class = _meshcat()
        root, package_dirs = scene_root(root), package_folders(package_dirs)
        if zmq_url is not None:
            zmq_url = reachable_zmq_url(zmq_url)
        urdf = getattr(model, "metadata", {}).get("urdf")
        if not urdf:
            raise UnsupportedOperationError(
                "the 3-D view needs a model loaded from a URDF file, and this one has none; "
                "load it with PinocchioModel.from_urdf or load_puma"
            )
        full, visual = visual_models(urdf, model.metadata.get("locked_joints") or {}, package_dirs)
        if full.nq != model.nq:
            raise InvalidInputError(
                f"the URDF {urdf} has {full.nq} joints but the model {model.nq}; "
                "draw the model with the URDF it was loaded from"
            )
        self.model = model
        self._server = None
        self._recorder: SceneRecorder | None = None
        if live and zmq_url is None:
            from puma_control.viz.loopback_server import start_loopback_server

            self._server, zmq_url, _ = start_loopback_server()
        if zmq_url is None:
            self._recorder = SceneRecorder()
            self.viewer = meshcat.Visualizer(window=self._recorder)
        else:
            with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL; we print it once
                self.viewer = meshcat.Visualizer(zmq_url=zmq_url)
            print(f"Meshcat viewer (this machine only): {self.url}")
        self._visualizer = visualizer_class(full, visual, visual)
        self._visualizer.initViewer(viewer=self.viewer)
        self._visualizer.loadViewerModel(rootNodeName=root)
        self._geometry = meshcat.geometry
        self._add_floor()
        self.legend = ""
        """Text shown at the bottom left of saved pages and notebook views."""

    @property
    def url(self) -> str:
        """Address of the live page, on this machine only (``http://127.0.0.1:.../static/``)."""
        if self._recorder is not None:
            raise UnsupportedOperationError(
                "this viewer has no server, so no URL; use notebook_view() or save_html(), or MeshcatViewer(model, live=True)"
            )
        return self.viewer.url()

    def display(self, q: np.ndarray) -> None:
        """Show the robot at joint positions ``q`` [rad] (or [m] for prismatic joints).

        Args:
            q: Joint positions, shape (nq,), finite.
        """
        self._visualizer.display(as_vector(q, self.model.nq, "q"))

    def animate(
        self,
        configurations: np.ndarray,
        *,
        fps: float = 30.0,
        draw: Callable[[Any, int], None] | None = None,
    ) -> None:
        """Load an animation into the scene: frame ``i`` shows the robot at
        ``configurations[i]`` (play it with the page's Animations controls).

        Args:
            configurations: Joint positions of each frame, shape (frames, nq).
            fps: Frames per second of the animation.
            draw: Called as ``draw(frame, i)`` to move other nodes in frame ``i``: ``frame``
                takes ``frame["path"].set_transform(matrix)`` and
                ``frame["path"].set_property(name, "vector3", value)``.
        """
        import meshcat.animation

        configurations = np.asarray(configurations, dtype=np.float64)
        if configurations.ndim != 2 or configurations.shape[1] != self.model.nq or len(configurations) == 0:
            raise InvalidInputError(
                f"configurations must have shape (frames >= 1, {self.model.nq}), got {configurations.shape}; "
                "pass one row of joint positions per frame"
            )
        if len(configurations) > MAX_FRAMES or not np.isfinite(configurations).all():
            raise InvalidInputError(
                f"configurations must be finite, at most {MAX_FRAMES} frames, got {len(configurations)} frames "
                f"with {int((~np.isfinite(configurations)).any(axis=1).sum())} non-finite; pass fewer, finite frames"
            )
        animation = meshcat.animation.Animation(default_framerate=as_positive_scalar(fps, "fps"))
        live = self._visualizer.viewer
        try:
            for index, q in enumerate(configurations):
                with animation.at_frame(live, index) as frame:
                    self._visualizer.viewer = frame  # Pinocchio's display writes this frame's transforms
                    self._visualizer.display(q)
                    if draw is not None:
                        draw(frame, index)
        finally:
            self._visualizer.viewer = live
        self.viewer.set_animation(animation, play=True, repetitions=1)

    def show_result(self, result: SimulationResult, *, fps: float = 30.0, speed: float = 1.0) -> None:
        """Animate ``result`` with its walls, force arrow, paths and a framed camera (see
        :func:`puma_control.viz.result_scene.show_result`).

        Args:
            result: A simulation of this viewer's robot.
            fps: Frames per second of the animation.
            speed: Playback speed (1 = real time).
        """
        from puma_control.viz.result_scene import show_result

        show_result(self, result, fps=fps, speed=speed)

    def page(self) -> str:
        """The current scene (and animation) as one HTML page that opens from a file."""
        if self._recorder is not None:
            return self._recorder.html(legend=self.legend)
        return self.viewer.static_html()

    def save_html(self, path: str | Path) -> Path:
        """Write the current scene (and animation) as one HTML file that opens without a
        server or a network.

        Args:
            path: The file to write (its folder is created).

        Raises:
            InvalidInputError: ``path`` is a folder, under a file, or cannot be written.
        """
        out = writable_page(path)
        page = self.page()
        try:
            out.write_text(page, encoding="utf-8")
        except OSError as exc:
            raise InvalidInputError(f"cannot write the page {out}: {exc.strerror or exc}; pass another path") from exc
        return out

    def notebook_view(self, height: int = 480):
        """The scene in a notebook cell (``IPython.display.HTML``; make it the cell's last
        expression or pass it to ``display``). It is a snapshot: later changes need a new
        view. It needs no server, so it also shows in saved and exported notebooks.

        Args:
            height: Height of the view, in [px].
        """
        from html import escape

        from IPython.display import HTML

        try:
            pixels = float(height)
        except (TypeError, ValueError):
            pixels = math.nan
        if not (math.isfinite(pixels) and 50 <= pixels <= 10_000):
            raise InvalidInputError(f"height is {height!r}; pass a number of pixels in [50, 10000] (default 480)")

        return HTML(
            f'<div style="height: {int(height)}px; width: 100%; resize: vertical; overflow: hidden">'
            f'<iframe srcdoc="{escape(self.page(), quote=True)}" style="width: 100%; height: 100%; border: none">'
            "</iframe></div>"
        )

    def close(self) -> None:
        """Stop the Meshcat server started for this viewer (nothing without one)."""
        if self._server is not None:
            from puma_control.viz.loopback_server import stop_server

            stop_server(self._server)
            self._server = None
