"""The Meshcat viewer: local server only, scene, animation, static HTML."""

from __future__ import annotations

import base64
import re
from urllib.parse import urlparse

import numpy as np
import pytest

from puma_control import PinocchioModel, load_puma
from puma_control.errors import InvalidInputError, UnsupportedOperationError
from puma_control.report.studies.computed_torque import run_computed_torque
from puma_control.viz import MeshcatViewer


@pytest.fixture(scope="module")
def viewer():
    view = MeshcatViewer(load_puma())
    yield view
    view.close()


def test_server_listens_on_localhost_only(viewer):
    assert urlparse(viewer.url).hostname == "127.0.0.1"


def test_scene_animation_and_static_html(viewer, tmp_path):
    result, _, _ = run_computed_torque("true", quick=True)
    viewer.display(result.q[0])
    viewer.add_wall("wall", [0.8, 0.0, 0.5], [-1.0, 0.0, 0.0])
    viewer.show_result(result, fps=10)
    page = viewer.save_html(tmp_path / "view.html").read_text()
    assert page.lstrip().startswith("<!DOCTYPE html>")
    # The scene is embedded as base64 msgpack commands; decode them and look for our nodes.
    commands = b"".join(base64.b64decode(blob) for blob in re.findall(r"base64,([A-Za-z0-9+/=]+)", page))
    for node in (b"/meshcat/robot", b"/meshcat/environment/wall", b"/meshcat/paths/end_effector", b"set_animation"):
        assert node in commands, node


def test_bad_input(viewer):
    with pytest.raises(InvalidInputError):
        viewer.display(np.zeros(6))
    with pytest.raises(InvalidInputError):
        viewer.add_path("p", np.zeros((5, 2)))


def test_needs_a_urdf_model():
    bare = PinocchioModel(load_puma().pinocchio_model)
    with pytest.raises(UnsupportedOperationError, match="URDF"):
        MeshcatViewer(bare)


def test_cli_run_writes_a_3d_page(tmp_path):
    from puma_control.cli import main

    assert main(["run", "ct-matched", "--quick", "--view", "--out", str(tmp_path)]) == 0
    page = tmp_path / "ct-matched" / "ct-matched__main_3d.html"
    assert page.stat().st_size > 100_000  # the viewer's JavaScript and the animation
