"""Catalogue: bad input to the 3-D view (results that cannot be drawn, wrong robots, bad
frame rates, pages into bad paths, missing meshes, Meshcat addresses that are not this
machine's or have no server, and the ``replay`` and ``run --view`` commands), each refused
before a scene is built or a file written."""

from __future__ import annotations

import dataclasses
import re
import socket
import sys
from functools import lru_cache
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from test_hardening_catalogue import Case, CommandFailed, case_ids, check_case, run_cli

from puma_control import PinocchioModel, load_puma
from puma_control.controllers import ComputedTorque
from puma_control.environment import PenaltyWall
from puma_control.errors import (
    InvalidInputError,
    MissingDependencyError,
    UnknownNameError,
    UnsupportedOperationError,
    URDFError,
    URDFFileNotFoundError,
)
from puma_control.simulation import Simulator
from puma_control.simulation.result import SimulationResult
from puma_control.trajectories import Constant

Q0 = np.array([0.0, -0.5, 0.5])
ROWS = ("t", "q", "v", "tau", "tau_command", "ee_position", "ee_velocity", "external_wrench", "contact_force")


@lru_cache(maxsize=1)
def puma() -> PinocchioModel:
    return load_puma()


@lru_cache(maxsize=1)
def wall_result() -> SimulationResult:
    """50 ms of the 3-DOF PUMA holding still beside a wall (its metadata names the URDF and the wall)."""
    plant = puma()
    wall = PenaltyWall(
        point=plant.frame_position(Q0) + [0.05, 0.0, 0.0], normal=[-1.0, 0.0, 0.0], stiffness=1e4, ee_mass=13.42
    )
    return Simulator(plant, ComputedTorque(plant, Constant(Q0)), dt=1e-3, environment=[wall]).run(0.05, Q0)


def changed(**fields) -> SimulationResult:
    """The wall result with ``fields`` replaced; ``plant=...`` and ``walls=...`` change its metadata."""
    base = wall_result()
    metadata = dict(base.metadata)
    for key in ("plant", "walls"):
        if key in fields:
            metadata[key] = fields.pop(key)
    return dataclasses.replace(base, metadata=metadata, **fields)


def plant(**changes) -> dict:
    return {**wall_result().metadata["plant"], **changes}


def with_nan(name: str, row: int = 3, value: float = np.nan) -> SimulationResult:
    array = getattr(wall_result(), name).copy()
    array[row, 0] = value
    return changed(**{name: array})


def zero_rows() -> SimulationResult:
    """The wall result with every row removed (its metadata kept)."""
    base = wall_result()
    return dataclasses.replace(
        base,
        **{name: getattr(base, name)[:0] for name in ROWS},
        telemetry={k: v[:0] for k, v in base.telemetry.items()},
        environment={k: v[:0] for k, v in base.environment.items()},
    )


def save_html(result, page: str = "view.html", **options):
    """An action that writes the 3-D page of ``result`` (or ``result()``) to ``tmp/page``."""

    def action(tmp_path):
        from puma_control.viz import save_result_html

        return save_result_html(result() if callable(result) else result, tmp_path / page, **options)

    return action


def viewer(**options):
    from puma_control.viz import MeshcatViewer

    return MeshcatViewer(puma(), **options)


def on_viewer(method: str, *args, **kwargs):
    """An action that calls ``MeshcatViewer(puma()).<method>(*args, **kwargs)``."""
    return lambda tmp_path: getattr(viewer(), method)(*args, **kwargs)


def viewer_of_a_model_without_urdf(tmp_path):
    from puma_control.viz import MeshcatViewer

    return MeshcatViewer(PinocchioModel(puma().pinocchio_model))


def six_joint_result_on_a_three_joint_viewer(tmp_path):
    base, rows = wall_result(), len(wall_result())
    six = dataclasses.replace(
        base, q=np.zeros((rows, 6)), v=np.zeros((rows, 6)), tau=np.zeros((rows, 6)), tau_command=np.zeros((rows, 6))
    )
    return viewer().show_result(six)


def page_under_a_file(tmp_path):
    (tmp_path / "taken").write_text("a file, not a folder")
    return save_html(wall_result, "taken/view.html")(tmp_path)


def page_in_a_read_only_folder(tmp_path):
    with mock.patch("puma_control.viz.view_checks.os.access", return_value=False):  # tests may run as root
        return save_html(wall_result)(tmp_path)


def urdf_with_a_missing_mesh(tmp_path, filename: str) -> PinocchioModel:
    text = Path(puma().metadata["urdf"]).read_text()
    text = re.sub(r"<box [^>]*/>", f'<mesh filename="{filename}"/>', text, count=1)
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    return PinocchioModel.from_urdf(path, locked_joints=puma().metadata["locked_joints"])


def missing_relative_mesh(tmp_path):
    from puma_control.viz import MeshcatViewer

    return MeshcatViewer(urdf_with_a_missing_mesh(tmp_path, "meshes/base.stl"))


def missing_package_mesh(tmp_path):
    from puma_control.viz import MeshcatViewer

    return MeshcatViewer(urdf_with_a_missing_mesh(tmp_path, "package://puma_meshes/base.stl"))


def free_port() -> int:
    """A port of 127.0.0.1 on which nothing listens (bound, then released)."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def saved_result(tmp_path) -> str:
    return str(wall_result().save(tmp_path / "run.npz"))


def replay(*args: str):
    """An action that runs ``puma-control replay RESULT ARGS`` on a saved wall result; ``{tmp}``
    in an argument is the temporary folder."""
    return lambda tmp_path: run_cli(
        "replay", saved_result(tmp_path), *(a.replace("{tmp}", str(tmp_path)) for a in args)
    )


def replay_of_a_text_file(tmp_path):
    (tmp_path / "run.npz").write_text("t,q\n0,1\n")
    run_cli("replay", str(tmp_path / "run.npz"))


def run_view_without_meshcat(tmp_path):
    with mock.patch.dict(sys.modules, {"meshcat": None}):  # `import meshcat` raises ImportError
        run_cli("run", "ct-matched", "--quick", "--view", "--quiet", "--out", str(tmp_path / "out"))


def nothing_simulated(error):
    assert "Traceback" not in error.stderr


CASES = [
    Case(
        "result without a plant URDF",
        save_html(lambda: changed(plant={"name": "arm"})),
        UnsupportedOperationError,
        "names no URDF file",
        remedy="draw it with MeshcatViewer(plant_model).show_result(result) and the plant's model",
    ),
    Case(
        "result whose URDF file is gone",
        save_html(lambda: changed(plant=plant(urdf="/nonexistent/arm.urdf"))),
        URDFFileNotFoundError,
        "not found",
        remedy="check the path",
    ),
    Case(
        "result whose metadata plant is not a dict",
        save_html(lambda: changed(plant="puma560")),
        InvalidInputError,
        "'plant' is a str, not a dict",
        remedy="pass a result written by the Simulator, or draw it with",
    ),
    Case(
        "result whose plant URDF is a number",
        save_html(lambda: changed(plant=plant(urdf=42))),
        InvalidInputError,
        "plant URDF is 42",
        remedy="pass a result written by the Simulator, or draw it with",
    ),
    Case(
        "result whose locked joints are a list",
        save_html(lambda: changed(plant=plant(locked_joints=["joint4"]))),
        InvalidInputError,
        "locked joints ['joint4']",
        remedy="pass a result written by the Simulator, or draw it with",
    ),
    Case(
        "result locking a joint its URDF lacks",
        save_html(lambda: changed(plant=plant(locked_joints={"joint9": 0.0}))),
        UnknownNameError,
        "unknown joint 'joint9'",
        remedy="use one of the known joints",
    ),
    Case(
        "result whose end-effector frame is not in its URDF",
        save_html(lambda: changed(plant=plant(ee_frame="gripper"))),
        UnknownNameError,
        "unknown frame 'gripper'",
        remedy="use one of the known frames",
    ),
    Case(
        "result whose end-effector frame is a number",
        save_html(lambda: changed(plant=plant(ee_frame=7))),
        InvalidInputError,
        "end-effector frame 7",
        remedy="pass a result written by the Simulator, or draw it with",
    ),
    Case(
        "result of zero rows",
        save_html(zero_rows),
        InvalidInputError,
        "has no row",
        remedy="pass a result of at least one step",
    ),
    Case(
        "NaN in q",
        save_html(lambda: with_nan("q")),
        InvalidInputError,
        "q has NaN or inf at rows [3]",
        remedy="pass a result whose drawn arrays are finite",
    ),
    Case(
        "NaN in the end-effector path",
        save_html(lambda: with_nan("ee_position", 7)),
        InvalidInputError,
        "ee_position has NaN or inf at rows [7]",
        remedy="pass a result whose drawn arrays are finite",
    ),
    Case(
        "infinite external wrench",
        save_html(lambda: with_nan("external_wrench", 0, np.inf)),
        InvalidInputError,
        "external_wrench has NaN or inf at rows [0]",
        remedy="pass a result whose drawn arrays are finite",
    ),
    Case(
        "result of a 6-joint robot on a 3-joint viewer",
        six_joint_result_on_a_three_joint_viewer,
        InvalidInputError,
        "the result has 6 joint positions but the viewer's robot 3",
        remedy="draw it with a viewer of the result's own robot",
    ),
    Case(
        "walls that are not a list",
        save_html(lambda: changed(walls={"name": "wall"})),
        InvalidInputError,
        "walls are a dict, not a list",
        remedy="pass a result written by the Simulator",
    ),
    Case(
        "wall without a name",
        save_html(lambda: changed(walls=[{"point": [0, 0, 0], "normal": [1, 0, 0]}])),
        InvalidInputError,
        "has no name",
        remedy="pass a result written by the Simulator",
    ),
    Case(
        "wall with a zero normal",
        save_html(lambda: changed(walls=[{"name": "w", "point": [0, 0, 0], "normal": [0, 0, 0]}])),
        InvalidInputError,
        "wall 'w' has normal [0, 0, 0]",
        remedy="give it a normal of three finite numbers that are not all zero",
    ),
    Case(
        "wall with a point of two numbers",
        save_html(lambda: changed(walls=[{"name": "w", "point": [0, 0], "normal": [1, 0, 0]}])),
        InvalidInputError,
        "wall 'w' has point [0, 0]",
        remedy="give it a point of three finite numbers",
    ),
    Case("fps = 0", save_html(wall_result, fps=0), InvalidInputError, "fps is 0", remedy="pass a finite number > 0"),
    Case(
        "NaN fps",
        save_html(wall_result, fps=float("nan")),
        InvalidInputError,
        "fps is nan",
        remedy="pass a finite number > 0",
    ),
    Case(
        "fps that makes millions of frames",
        save_html(wall_result, fps=1e9),
        InvalidInputError,
        "more than 20000",
        remedy="lower fps or raise speed",
    ),
    Case(
        "negative playback speed",
        lambda p: viewer().show_result(wall_result(), speed=-1.0),
        InvalidInputError,
        "speed is -1.0",
        remedy="pass a finite number > 0",
    ),
    Case(
        "result that is not a SimulationResult",
        save_html({"t": [0.0]}),
        InvalidInputError,
        "result is a dict",
        remedy="pass a SimulationResult",
    ),
    Case(
        "page path that is a folder",
        save_html(wall_result, "."),
        InvalidInputError,
        "is a folder",
        remedy="pass a file name inside it, such as 'view.html'",
    ),
    Case(
        "page path under a file",
        page_under_a_file,
        InvalidInputError,
        "cannot create the page's folder",
        remedy="pass another path",
    ),
    Case(
        "page in a read-only folder",
        page_in_a_read_only_folder,
        InvalidInputError,
        "cannot be written",
        remedy="pass another path",
    ),
    Case(
        "viewer page saved into a folder",
        lambda p: viewer().save_html(p),
        InvalidInputError,
        "is a folder",
        remedy="pass a file name inside it, such as 'view.html'",
    ),
    Case(
        "package_dirs given as one string",
        lambda p: viewer(package_dirs=str(p)),
        InvalidInputError,
        "package_dirs is",
        remedy="pass a list of folders",
    ),
    Case(
        "package folder that does not exist",
        save_html(wall_result, package_dirs=["/nonexistent/meshes"]),
        InvalidInputError,
        "the package folder /nonexistent/meshes does not exist",
        remedy="pass the folder that contains the package folders",
    ),
    Case(
        "mesh file missing (relative path)",
        missing_relative_mesh,
        URDFError,
        "mesh 'meshes/base.stl' not found",
        remedy="put the mesh there or correct the filename in the URDF",
    ),
    Case(
        "mesh file missing (package://)",
        missing_package_mesh,
        URDFError,
        "mesh 'package://puma_meshes/base.stl' not found",
        remedy="pass package_dirs=[the folder that contains the package folder 'puma_meshes']",
    ),
    Case(
        "zmq_url that is an http address",
        lambda p: viewer(zmq_url="http://127.0.0.1:7000/static/"),
        InvalidInputError,
        "is not a ZeroMQ address",
        remedy="pass 'tcp://127.0.0.1:PORT'",
    ),
    Case(
        "zmq_url of another machine",
        lambda p: viewer(zmq_url="tcp://192.0.2.1:6000"),
        InvalidInputError,
        "is not on this machine",
        remedy="pass 'tcp://127.0.0.1:PORT'",
    ),
    Case(
        "zmq_url with a port out of range",
        lambda p: viewer(zmq_url="tcp://127.0.0.1:70000"),
        InvalidInputError,
        "is not a ZeroMQ address",
        remedy="pass 'tcp://127.0.0.1:PORT'",
    ),
    Case(
        "zmq_url of a port with no server",
        lambda p: viewer(zmq_url=f"tcp://127.0.0.1:{free_port()}"),
        InvalidInputError,
        "no Meshcat server answers",
        remedy="start one (meshcat-server) and pass the zmq_url it prints, or use MeshcatViewer(model,",
    ),
    Case(
        "scene root with a slash",
        lambda p: viewer(root="robots/puma"),
        InvalidInputError,
        "root is 'robots/puma'",
        remedy="pass a non-empty node name without '/', such as 'robot'",
    ),
    Case(
        "viewer of a model built without a URDF file",
        viewer_of_a_model_without_urdf,
        UnsupportedOperationError,
        "URDF",
        remedy="load it with PinocchioModel.from_urdf or load_puma",
    ),
    Case(
        "display of q of the wrong length",
        on_viewer("display", np.zeros(6)),
        InvalidInputError,
        "q must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "display of NaN q",
        on_viewer("display", [0.0, np.nan, 0.0]),
        InvalidInputError,
        "q contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "animation with a NaN frame",
        on_viewer("animate", np.array([Q0, [np.nan, 0.0, 0.0]])),
        InvalidInputError,
        "with 1 non-finite",
        remedy="pass fewer, finite frames",
    ),
    Case(
        "wall drawn with a zero normal",
        on_viewer("add_wall", "w", Q0, np.zeros(3)),
        InvalidInputError,
        "normal is zero",
        remedy="give the direction out of the wall",
    ),
    Case(
        "path of one point",
        on_viewer("add_path", "p", np.zeros((1, 3))),
        InvalidInputError,
        "got (1, 3)",
        remedy="pass two points or more",
    ),
    Case(
        "notebook view of height 0",
        on_viewer("notebook_view", 0),
        InvalidInputError,
        "height is 0",
        remedy="pass a number of pixels in [50, 10000]",
    ),
    Case(
        "replay of a missing file",
        lambda p: run_cli("replay", str(p / "nope.npz")),
        CommandFailed,
        "no such result file",
        remedy="write one with `puma-control run NAME`",
    ),
    Case(
        "replay of a file that is not a result",
        replay_of_a_text_file,
        CommandFailed,
        "not an .npz archive",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "replay --fps 0",
        replay("--fps", "0"),
        CommandFailed,
        "--fps is 0.0",
        remedy="pass a number of frames per second > 0",
    ),
    Case(
        "replay --html into a folder",
        replay("--html", "{tmp}"),
        CommandFailed,
        "is a folder",
        remedy="pass a file name inside it, such as 'view.html'",
    ),
    Case(
        "replay --package-dir that does not exist",
        replay("--package-dir", "/nonexistent/meshes"),
        CommandFailed,
        "does not exist",
        remedy="pass the folder that contains the package folders",
    ),
    Case(
        "run --view without meshcat",
        run_view_without_meshcat,
        CommandFailed,
        "needs meshcat",
        nothing_simulated,
        remedy="install it",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_viewer_input(case, tmp_path):
    check_case(case, tmp_path)


def test_run_view_without_meshcat_simulates_nothing(tmp_path):
    with pytest.raises(CommandFailed):
        run_view_without_meshcat(tmp_path)
    assert list((tmp_path / "out").iterdir()) == []


def test_a_bad_page_path_is_refused_before_the_robot_is_loaded(tmp_path):
    with mock.patch("puma_control.viz.result_pages.result_model") as loaded, pytest.raises(InvalidInputError):
        save_html(wall_result, ".")(tmp_path)
    loaded.assert_not_called()


def test_missing_meshcat_is_a_package_error():
    from puma_control.viz.view_checks import meshcat_available

    with mock.patch.dict(sys.modules, {"meshcat": None}), pytest.raises(MissingDependencyError, match="pip install"):
        meshcat_available()


def test_the_wall_result_itself_draws(tmp_path):
    page = save_html(wall_result)(tmp_path)
    assert page.stat().st_size > 100_000  # the viewer's script is inside the page
