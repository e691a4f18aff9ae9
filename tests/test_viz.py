"""The 3-D view: a scene that needs no server, a live server on loopback only, mesh paths,
the result scene (walls, force arrow, paths, camera), replay and progress."""

from __future__ import annotations

import base64
import io
import math
import os
import re
import struct
import urllib.request
from pathlib import Path

import numpy as np
import pytest
import umsgpack

from puma_control import PinocchioModel, load_puma
from puma_control.environment import PenaltyWall
from puma_control.errors import InvalidInputError, UnsupportedOperationError, URDFError
from puma_control.simulation import SimulationResult, Simulator
from puma_control.viz import MeshcatViewer, save_result_html, show_result
from puma_control.viz.camera import frame_points
from puma_control.viz.result_scene import force_scale, reference_path
from puma_control.viz.shapes import rotation_taking_y_to, tube_mesh

WALL_DEPTH = 0.005  # [m] the tool starts this far inside the wall
FK_TOLERANCE = 1e-9  # [m] forward kinematics of the same q, two code paths


class HoldStill:
    """PD + gravity compensation about the start pose (enough to press on a wall)."""

    def __init__(self, model, kp=400.0, kd=40.0):
        self.model, self.kp, self.kd = model, kp, kd

    def reset(self, t0, measurement):
        self.q_goal = measurement.q.copy()

    def update(self, t, m):
        self._desired = self.q_goal
        return self.model.gravity(m.q) + self.kp * (self.q_goal - m.q) - self.kd * m.v

    def telemetry(self):
        return {"q_desired": self.q_goal}


def _commands(page: str) -> list[dict]:
    blobs = re.findall(r"octet-binary;base64,([A-Za-z0-9+/=]+)", page)
    return [umsgpack.unpackb(base64.b64decode(blob)) for blob in blobs]


@pytest.fixture(scope="module")
def puma():
    return load_puma()


@pytest.fixture(scope="module")
def wall_result(puma):
    q0 = puma.named_configurations["qn"]
    p0 = puma.frame_position(q0)
    normal = np.array([-1.0, 0.0, 0.0])
    wall = PenaltyWall(p0 + WALL_DEPTH * normal, normal, damping=200.0, name="plate")
    return Simulator(puma, HoldStill(puma), environment=[wall]).run(0.3, q0=q0)


def test_static_viewer_has_no_server(puma):
    viewer = MeshcatViewer(puma)
    with pytest.raises(UnsupportedOperationError, match="no server"):
        _ = viewer.url
    viewer.close()  # nothing to stop


def _listening_addresses(pid: int) -> list[str]:
    """Local addresses of the TCP sockets in LISTEN state that process ``pid`` holds."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        target = os.readlink(fd)
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    addresses = []
    for table, width in (("tcp", 8), ("tcp6", 32)):
        for line in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in inodes:  # 0A: LISTEN
                addresses.append(fields[1][:width])
    return addresses


@pytest.mark.skipif(not Path("/proc/self/net/tcp").exists(), reason="needs Linux /proc to read socket tables")
def test_live_server_listens_on_loopback_only(puma, capsys):
    viewer = MeshcatViewer(puma, live=True)
    try:
        printed = capsys.readouterr().out
        assert printed.count("http://127.0.0.1:") == 1, printed  # the URL, once
        addresses = _listening_addresses(viewer._server.pid)
        assert len(addresses) >= 2, addresses  # the web server and the ZeroMQ socket
        assert set(addresses) == {"0100007F"}, addresses  # 127.0.0.1 (little-endian hex), nothing else
        with urllib.request.urlopen(viewer.url, timeout=10) as page:
            assert page.status == 200
        viewer.display(puma.named_configurations["qn"])
        assert "/meshcat/robot" in str(_commands(viewer.page()))
    finally:
        viewer.close()
    assert viewer._server is None


def test_scene_page_needs_no_network(puma, wall_result, tmp_path):
    viewer = MeshcatViewer(puma)
    show_result(viewer, wall_result, fps=10)
    page = viewer.save_html(tmp_path / "view.html").read_text()
    assert page.lstrip().startswith("<!DOCTYPE html>")
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", page)  # everything is inside the file
    paths = {command.get("path") for command in _commands(page)}
    for node in (
        "/meshcat/robot/visuals",
        "/meshcat/environment/plate",
        "/meshcat/paths/end_effector",
        "/meshcat/paths/reference",
        "/meshcat/forces/tool/shaft",
        "/Cameras/default/rotated/<object>",
    ):
        assert any(str(p).startswith(node) for p in paths), node
    assert "force on the tool" in viewer.legend and "10 cm = " in viewer.legend


def test_walls_and_frame_are_recorded_in_the_metadata(wall_result, tmp_path):
    loaded = SimulationResult.load(wall_result.save(tmp_path / "wall.npz"))
    (wall,) = loaded.metadata["walls"]
    assert wall["name"] == "plate"
    np.testing.assert_allclose(wall["normal"], [-1.0, 0.0, 0.0])
    assert loaded.metadata["plant"]["ee_frame"] == "ee"


def test_force_arrow_is_the_force_on_the_tool_to_scale(puma, wall_result):
    viewer = MeshcatViewer(puma)
    show_result(viewer, wall_result, fps=10)
    forces = wall_result.external_wrench[:, :3]
    assert np.linalg.norm(forces[0]) == pytest.approx(1e4 * WALL_DEPTH, rel=0.05)  # k * depth at rest
    scale = force_scale(np.linalg.norm(forces, axis=1).max())
    (animation,) = [c for c in _commands(viewer.page()) if c["type"] == "set_animation"]
    clips = {entry["path"]: entry["clip"] for entry in animation["animations"]}
    tracks = {track["name"]: track["keys"] for track in clips["/meshcat/forces/tool/shaft"]["tracks"]}
    first = tracks[".scale"][0]["value"][1]
    assert first == pytest.approx(np.linalg.norm(forces[0]) * scale, rel=1e-9)  # length [m] = |f| [N] * scale
    # The arrow points along the force (out of the wall, -x) and ends at the tool.
    centre = np.array(tracks[".position"][0]["value"])
    tip = wall_result.ee_position[0]
    direction = (tip - centre) / np.linalg.norm(tip - centre)
    np.testing.assert_allclose(direction, forces[0] / np.linalg.norm(forces[0]), atol=1e-9)


@pytest.mark.parametrize(("force", "scale"), [(20.0, 0.01), (250.0, 0.001), (2.0, 0.1), (0.0, 0.01), (40.0, 0.005)])
def test_force_scale_is_round_and_fits(force, scale):
    assert force_scale(force) == pytest.approx(scale)
    assert force * force_scale(force) <= 0.3 + 1e-12


def test_reference_path_of_a_joint_space_controller(puma, wall_result):
    reference = reference_path(wall_result, puma)
    expected = puma.frame_position(wall_result.telemetry["q_desired"][0])
    np.testing.assert_allclose(reference[0], expected, atol=FK_TOLERANCE)
    assert reference.shape == (len(wall_result), 3)


def test_camera_frames_the_points_exactly():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(50, 3))
    fill, half_fov = 0.6, math.radians(75.0) / 2
    target, position = frame_points(points, fill=fill, margin=0.1)
    radius = np.linalg.norm(points - target, axis=1).max() + 0.1
    distance = np.linalg.norm(position - target)
    # The bounding sphere's silhouette spans `fill` of the view's height.
    assert math.tan(math.asin(radius / distance)) / math.tan(half_fov) == pytest.approx(fill, rel=1e-12)
    axis = (target - position) / distance
    angles = np.arccos((points - position) @ axis / np.linalg.norm(points - position, axis=1))
    assert angles.max() < half_fov  # every point is inside the view
    with pytest.raises(InvalidInputError):
        frame_points(np.full((2, 3), np.nan))


def test_tube_and_rotation_geometry():
    rotation = rotation_taking_y_to([0.3, -0.2, 0.9])
    np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
    np.testing.assert_allclose(rotation[:, 1], np.array([0.3, -0.2, 0.9]) / np.linalg.norm([0.3, -0.2, 0.9]))
    path = np.column_stack([np.linspace(0, 1, 1000), np.zeros(1000), np.zeros(1000)])
    vertices, faces = tube_mesh(path, 0.01, sides=8)
    assert len(vertices) == 400 * 8  # resampled
    distance_to_axis = np.linalg.norm(vertices[:, 1:], axis=1)
    np.testing.assert_allclose(distance_to_axis, 0.01, rtol=1e-9)
    assert faces.max() < len(vertices)


def _write_stl(path: Path) -> None:
    triangles = [((0, 0, 0), (0.1, 0, 0), (0, 0.1, 0)), ((0, 0, 0), (0, 0, 0.1), (0.1, 0, 0))]
    with path.open("wb") as out:
        out.write(b"\0" * 80 + struct.pack("<I", len(triangles)))
        for triangle in triangles:
            out.write(struct.pack("<3f", 0, 0, 0))
            for vertex in triangle:
                out.write(struct.pack("<3f", *vertex))
            out.write(b"\0\0")


_URDF = """<robot name="r"><link name="base"/>
<link name="l1"><inertial><mass value="1"/><origin xyz="0 0 0.1"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
<visual><geometry><mesh filename="{mesh}"/></geometry></visual></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""


@pytest.mark.parametrize("mesh", ["../meshes/part.stl", "package://my_arm/meshes/part.stl", "file://{root}/part.stl"])
def test_user_urdf_mesh_paths_resolve(tmp_path, mesh):
    (tmp_path / "my_arm" / "urdf").mkdir(parents=True)
    (tmp_path / "my_arm" / "meshes").mkdir()
    _write_stl(tmp_path / "my_arm" / "meshes" / "part.stl")
    _write_stl(tmp_path / "part.stl")
    urdf = tmp_path / "my_arm" / "urdf" / "arm.urdf"
    urdf.write_text(_URDF.format(mesh=mesh.format(root=tmp_path)))
    viewer = MeshcatViewer(PinocchioModel.from_urdf(urdf))
    meshes = [c for c in _commands(viewer.page()) if c["type"] == "set_object" and "visuals" in c["path"]]
    assert len(meshes) == 1


def test_missing_mesh_says_where_it_looked_and_what_to_pass(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(_URDF.format(mesh="package://elsewhere/part.stl"))
    with pytest.raises(URDFError, match="package_dirs"):
        MeshcatViewer(PinocchioModel.from_urdf(urdf))
    other = tmp_path / "shared" / "elsewhere"
    other.mkdir(parents=True)
    _write_stl(other / "part.stl")
    MeshcatViewer(PinocchioModel.from_urdf(urdf), package_dirs=[tmp_path / "shared"])


def test_panda_meshes_from_example_robot_data():
    from puma_control.robots.example_robots import load_example_robot

    panda = load_example_robot("panda")
    viewer = MeshcatViewer(panda)
    viewer.display(np.zeros(panda.nq))
    meshes = [c for c in _commands(viewer.page()) if c["type"] == "set_object" and "visuals" in c["path"]]
    assert len(meshes) >= 10  # link0-7, hand, fingers
    assert sum(c["object"]["object"].get("format") == "dae" for c in meshes) >= 10


def test_bad_input(puma):
    viewer = MeshcatViewer(puma)
    with pytest.raises(InvalidInputError):
        viewer.display(np.zeros(6))
    with pytest.raises(InvalidInputError):
        viewer.add_path("p", np.zeros((5, 2)))
    with pytest.raises(InvalidInputError):
        viewer.animate(np.zeros((3, 6)))
    with pytest.raises(UnsupportedOperationError, match="URDF"):
        MeshcatViewer(PinocchioModel(puma.pinocchio_model))


def test_notebook_view_embeds_the_scene(puma):
    viewer = MeshcatViewer(puma)
    html = viewer.notebook_view(height=300)._repr_html_()
    assert html.count("<iframe srcdoc=") == 1 and "height: 300px" in html
    assert "MeshCat.Viewer" in html


def test_progress_is_reported_along_the_run(puma):
    calls = []
    Simulator(puma, HoldStill(puma)).run(0.5, q0=puma.named_configurations["qn"], progress=lambda d, t: calls.append(d))
    assert calls[0] == 0.0 and calls[-1] == pytest.approx(0.5)
    assert np.all(np.diff(calls) > 0) and 50 <= len(calls) <= 102


class _Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize(
    ("stream", "quiet", "drawn"), [(_Terminal, False, True), (_Terminal, True, False), (io.StringIO, False, False)]
)
def test_progress_bar_only_on_a_terminal_and_not_quiet(puma, monkeypatch, stream, quiet, drawn):
    import puma_control.cli.progress as progress

    monkeypatch.setattr(progress, "SHOW_AFTER", 0.0)
    out = stream()
    with progress.simulation_progress("hold", quiet=quiet, stream=out):
        Simulator(puma, HoldStill(puma)).run(0.2, q0=puma.named_configurations["qn"])
    assert ("simulated" in out.getvalue()) == drawn


def test_cli_run_view_and_replay(tmp_path, capsys):
    from puma_control.cli import main

    assert main(["run", "ct-matched", "--quick", "--view", "--out", str(tmp_path)]) == 0
    page = tmp_path / "ct-matched" / "ct-matched__main_3d.html"
    assert page.stat().st_size > 100_000  # the viewer's JavaScript and the animation
    assert "http://" not in capsys.readouterr().out  # no server, so no URL
    replayed = tmp_path / "replayed.html"
    assert main(["replay", str(tmp_path / "ct-matched" / "ct-matched__main.npz"), "--html", str(replayed)]) == 0
    assert "/meshcat/paths/reference" in str(_commands(replayed.read_text()))
    assert main(["replay", str(tmp_path / "missing.npz")]) == 2
    assert "no such result file" in capsys.readouterr().err


def test_save_result_html_of_a_saved_wall_result(wall_result, tmp_path):
    loaded = SimulationResult.load(wall_result.save(tmp_path / "wall.npz"))
    page = save_result_html(loaded, tmp_path / "wall.html").read_text()
    assert "/meshcat/environment/plate" in str(_commands(page))
