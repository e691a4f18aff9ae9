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
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.errors import InvalidInputError, MissingDependencyError, UnsupportedOperationError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.validation import as_positive_scalar, as_vector
from puma_control.viz.camera import DEFAULT_DIRECTION, frame_points, to_camera_axes
from puma_control.viz.mesh_paths import visual_models
from puma_control.viz.shapes import grid_segments, rotation_taking_y_to, tube_mesh
from puma_control.viz.static_scene import SceneRecorder

if TYPE_CHECKING:
    from puma_control.simulation.result import SimulationResult

_SCENE_ROOTS = ("/meshcat", "/Axes")  # moved together so the camera's target is the origin


def _meshcat():
    try:
        import meshcat
        import meshcat.geometry
        from pinocchio.visualize import MeshcatVisualizer
    except ImportError as exc:  # pragma: no cover - meshcat is a runtime dependency
        raise MissingDependencyError("the 3-D view needs meshcat: pip install meshcat") from exc
    return meshcat, MeshcatVisualizer


class MeshcatViewer:
    """Meshcat view of a :class:`PinocchioModel` built from a URDF file.

    Args:
        model: The model to draw (its URDF and locked joints are read from its metadata).
        live: Start a Meshcat server on 127.0.0.1 and print its URL once (default: keep the
            scene in this process; no server).
        zmq_url: Connect to a running Meshcat server at this ZeroMQ address instead.
        package_dirs: Folders that contain the URDF's ``package://`` packages (the folders
            above the URDF file are searched too).
        root: Name of the robot's node in the scene.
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
        urdf = model.metadata.get("urdf")
        if not urdf:
            raise UnsupportedOperationError(
                "the 3-D view needs a model loaded from a URDF file, and this one has none; "
                "load it with PinocchioModel.from_urdf or load_puma"
            )
        full, visual = visual_models(urdf, model.metadata.get("locked_joints") or {}, package_dirs)
        if full.nq != model.nq:
            raise InvalidInputError(f"the URDF {urdf} has {full.nq} joints but the model {model.nq}")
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
                "this viewer has no server: use notebook_view() or save_html(), or MeshcatViewer(model, live=True)"
            )
        return self.viewer.url()

    def display(self, q: np.ndarray) -> None:
        """Show the robot at joint positions ``q`` [rad] (or [m] for prismatic joints)."""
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
                f"configurations must have shape (frames >= 1, {self.model.nq}), got {configurations.shape}"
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

    def robot_points(self, q: np.ndarray) -> np.ndarray:
        """World positions of the base and every joint at configuration ``q``, in [m], shape
        (njoints, 3): what the camera keeps in view.

        Args:
            q: Joint positions, shape (nq,).
        """
        import pinocchio as pin

        model, data = self._visualizer.model, self._visualizer.data
        pin.forwardKinematics(model, data, as_vector(q, self.model.nq, "q"))
        return np.array([placement.translation for placement in data.oMi])

    def add_wall(
        self,
        name: str,
        point: np.ndarray,
        normal: np.ndarray,
        *,
        size: float = 0.5,
        thickness: float = 0.01,
        color: int = 0x8888CC,
    ) -> None:
        """Draw a wall: a square plate in a plane, its body behind the plane.

        Args:
            name: Node name, under ``environment/``.
            point: Centre of the plate's face, world, in [m], shape (3,).
            normal: Normal of the plane pointing out of the wall, world, shape (3,) (any length).
            size: Side of the plate, in [m].
            thickness: Thickness of the plate, in [m].
            color: RGB colour, as 0xRRGGBB.
        """
        normal = as_vector(normal, 3, "normal")
        normal = normal / np.linalg.norm(normal)
        transform = np.eye(4)
        transform[:3, :3] = rotation_taking_y_to(normal)
        transform[:3, 3] = as_vector(point, 3, "point") - 0.5 * thickness * normal
        node = self.viewer[f"environment/{name}"]
        node.set_object(
            self._geometry.Box([size, thickness, size]),
            self._geometry.MeshLambertMaterial(color=color, opacity=0.55, transparent=True),
        )
        node.set_transform(transform)

    def add_path(self, name: str, points: np.ndarray, *, color: int = 0x22AA22, radius: float = 0.004) -> None:
        """Draw a tube of ``radius`` [m] through ``points`` [m], shape (N, 3), world (for
        example the end-effector path).

        Args:
            name: Node name, under ``paths/``.
            points: The path, world, in [m], shape (N >= 2, 3).
            color: RGB colour, as 0xRRGGBB.
            radius: Tube radius, in [m].
        """
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) < 2:
            raise InvalidInputError(f"points must have shape (N >= 2, 3), got {points.shape}")
        vertices, faces = tube_mesh(points, as_positive_scalar(radius, "radius"))
        self.viewer[f"paths/{name}"].set_object(
            self._geometry.TriangularMeshGeometry(vertices, faces), self._geometry.MeshLambertMaterial(color=color)
        )

    def _add_floor(self, half_size: float = 1.0, spacing: float = 0.1) -> None:
        """Replace meshcat's grid by one in the robot's base plane that moves with the scene."""
        self.viewer["/Grid"].set_property("visible", False)
        ends = grid_segments(np.zeros(3), half_size, spacing)
        self.viewer["floor"].set_object(
            self._geometry.LineSegments(
                self._geometry.PointsGeometry(ends.T), self._geometry.LineBasicMaterial(color=0x9999AA)
            )
        )

    def frame_camera(self, points: np.ndarray, *, direction: np.ndarray = DEFAULT_DIRECTION, fill: float = 0.9) -> None:
        """Aim the camera at the centre of ``points`` from ``direction`` so that they span
        ``fill`` of the view's height.

        The scene (robot, environment, paths, floor, axes) is shifted so that this centre is at
        the origin, where meshcat's orbit controls turn the camera.

        Args:
            points: Points to keep in view, world, in [m], shape (N, 3).
            direction: From the centre toward the camera, world.
            fill: Share of the view's height the points' bounding sphere spans, in (0, 1].
        """
        target, position = frame_points(points, direction=direction, fill=fill)
        shift = np.eye(4)
        shift[:3, 3] = -target
        for node in _SCENE_ROOTS:
            self.viewer[node].set_transform(shift)
        self.viewer["/Cameras/default/rotated/<object>"].set_property("position", to_camera_axes(position - target))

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
        """
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(self.page(), encoding="utf-8")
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
