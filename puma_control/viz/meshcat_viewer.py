"""A Meshcat 3-D view of a model and of simulation results, in the browser or a notebook.

The Meshcat server runs as a local subprocess bound to 127.0.0.1 (meshcat's default); nothing
listens on other interfaces. Drawing uses Pinocchio's ``MeshcatVisualizer`` with the URDF's
visual geometry (the PUMA's cylinders and boxes).

    viewer = MeshcatViewer(load_puma())
    print(viewer.url)                  # open in a browser
    viewer.display(q)                  # one configuration
    viewer.show_result(result)         # animate a SimulationResult (play it in the page)
    viewer.save_html("run.html")       # a self-contained page with the animation
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from puma_control.errors import InvalidInputError, MissingDependencyError, UnsupportedOperationError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.simulation.result import SimulationResult
from puma_control.validation import as_positive_scalar, as_vector


def _meshcat():
    try:
        import meshcat
        import meshcat.animation
        import meshcat.geometry
        from pinocchio.visualize import MeshcatVisualizer
    except ImportError as exc:  # pragma: no cover - meshcat is a runtime dependency
        raise MissingDependencyError("the 3-D view needs meshcat: pip install meshcat") from exc
    return meshcat, MeshcatVisualizer


class MeshcatViewer:
    """Meshcat view of a :class:`PinocchioModel` built from a URDF file.

    Args:
        model: The model to draw (its URDF and locked joints are read from its metadata).
        zmq_url: Connect to a running Meshcat server instead of starting one.
        root: Name of the robot's node in the scene.
    """

    def __init__(self, model: PinocchioModel, *, zmq_url: str | None = None, root: str = "robot") -> None:
        import pinocchio as pin

        meshcat, visualizer_class = _meshcat()
        urdf = model.metadata.get("urdf")
        if not urdf:
            raise UnsupportedOperationError(
                "the 3-D view needs a model loaded from a URDF file (PinocchioModel.from_urdf or load_puma)"
            )
        full, _, visual = pin.buildModelsFromUrdf(str(urdf))
        locked = model.metadata.get("locked_joints") or {}
        if locked:
            reference = pin.neutral(full)
            ids = []
            for name, value in locked.items():
                joint_id = full.getJointId(name)
                reference[full.joints[joint_id].idx_q] = value
                ids.append(joint_id)
            full, visual = pin.buildReducedModel(full, visual, ids, reference)
        self.model = model
        self.viewer = meshcat.Visualizer(zmq_url=zmq_url)
        self._visualizer = visualizer_class(full, visual, visual)
        self._visualizer.initViewer(viewer=self.viewer)
        self._visualizer.loadViewerModel(rootNodeName=root)
        self._meshcat = meshcat

    @property
    def url(self) -> str:
        """Address of the page, on this machine only (``http://127.0.0.1:.../static/``)."""
        return self.viewer.url()

    def display(self, q: np.ndarray) -> None:
        """Show the robot at joint positions ``q`` [rad]."""
        self._visualizer.display(as_vector(q, self.model.nq, "q"))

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
        """Draw a square plate of side ``size`` [m] in the plane through ``point`` with unit
        ``normal`` (world), its face on the plane and its body behind it."""
        geometry = self._meshcat.geometry
        normal = as_vector(normal, 3, "normal")
        normal = normal / np.linalg.norm(normal)
        transform = np.eye(4)
        # Any rotation that maps the box's x axis onto the normal.
        helper = np.array([0.0, 0.0, 1.0]) if abs(normal[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        y_axis = np.cross(helper, normal)
        y_axis /= np.linalg.norm(y_axis)
        transform[:3, :3] = np.column_stack([normal, y_axis, np.cross(normal, y_axis)])
        transform[:3, 3] = as_vector(point, 3, "point") - 0.5 * thickness * normal
        node = self.viewer[f"environment/{name}"]
        node.set_object(
            geometry.Box([thickness, size, size]),
            geometry.MeshLambertMaterial(color=color, opacity=0.6, transparent=True),
        )
        node.set_transform(transform)

    def add_path(self, name: str, points: np.ndarray, *, color: int = 0x22AA22) -> None:
        """Draw a polyline through ``points`` [m], shape (N, 3), world (for example the
        desired end-effector path)."""
        geometry = self._meshcat.geometry
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) < 2:
            raise InvalidInputError(f"points must have shape (N >= 2, 3), got {points.shape}")
        line = geometry.Line(geometry.PointsGeometry(points.T), geometry.LineBasicMaterial(color=color))
        self.viewer[f"paths/{name}"].set_object(line)

    def show_result(
        self, result: SimulationResult, *, fps: float = 30.0, speed: float = 1.0, path: bool = True
    ) -> None:
        """Load ``result`` as an animation in the page (play it with the page's controls), and
        draw the end-effector's path.

        Args:
            result: A simulation of this model.
            fps: Frames per second of the animation.
            speed: Playback speed (1 = real time).
            path: Also draw the end-effector path (red).
        """
        if result.q.shape[1] != self.model.nq:
            raise InvalidInputError(f"the result has {result.q.shape[1]} joints but the model {self.model.nq}")
        fps = as_positive_scalar(fps, "fps")
        speed = as_positive_scalar(speed, "speed")
        times = np.arange(result.t[0], result.t[-1] + 1e-12, speed / fps)
        indices = np.minimum(np.searchsorted(result.t, times), len(result.t) - 1)
        animation = self._meshcat.animation.Animation(default_framerate=fps)
        live = self._visualizer.viewer
        try:
            for frame_index, row in enumerate(indices):
                with animation.at_frame(live, frame_index) as frame:
                    self._visualizer.viewer = frame  # Pinocchio's display writes the frame's transforms
                    self._visualizer.display(result.q[row])
        finally:
            self._visualizer.viewer = live
        if path:
            self.add_path("end_effector", result.ee_position, color=0xCC2222)
        self.viewer.set_animation(animation, play=False)

    def save_html(self, path: str | Path) -> Path:
        """Write the current scene (and animation) as one HTML file that opens without a
        server."""
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(self.viewer.static_html())
        return out

    def close(self) -> None:
        """Stop the local Meshcat server started for this viewer."""
        window = getattr(self.viewer, "window", None)
        server = getattr(window, "server_proc", None)
        if server is not None:
            server.kill()
            server.wait()


def save_result_html(result: SimulationResult, path: str | Path, *, fps: float = 30.0) -> Path:
    """Write a self-contained HTML page that animates ``result`` in 3-D.

    The plant is rebuilt from the result's metadata (its URDF and locked joints); a local
    Meshcat server runs for the duration of the call.
    """
    plant_info = result.metadata.get("plant", {})
    if not plant_info.get("urdf"):
        raise UnsupportedOperationError("the result's metadata names no URDF file, so its robot cannot be drawn")
    model = PinocchioModel.from_urdf(plant_info["urdf"], locked_joints=plant_info.get("locked_joints"), validate=False)
    viewer = MeshcatViewer(model)
    try:
        viewer.show_result(result, fps=fps)
        return viewer.save_html(path)
    finally:
        viewer.close()
