"""Bad input gets a clear error from the package's own hierarchy, naming what was wrong."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import PinocchioModel, PumaControlError, load_puma
from puma_control.errors import InvalidInputError, UnknownNameError, URDFError, URDFFileNotFoundError
from puma_control.robots.puma560 import puma_urdf_path


def test_missing_urdf_file(tmp_path):
    with pytest.raises(URDFFileNotFoundError, match="not found") as info:
        PinocchioModel.from_urdf(tmp_path / "nope.urdf")
    assert isinstance(info.value, FileNotFoundError) and isinstance(info.value, PumaControlError)


def test_malformed_xml(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(URDFError, match="bad.urdf"):
        PinocchioModel.from_urdf(bad)


def test_invalid_urdf_structure(tmp_path):
    text = puma_urdf_path("true").read_text().replace('type="revolute"', 'type="spinning"', 1)
    bad = tmp_path / "invalid.urdf"
    bad.write_text(text)
    with pytest.raises(URDFError, match="invalid.urdf"):
        PinocchioModel.from_urdf(bad)


def test_unknown_frame_lists_known_frames():
    with pytest.raises(UnknownNameError, match="unknown frame 'tool'.*'ee'"):
        load_puma().frame_position(np.zeros(3), "tool")


def test_unknown_variant_and_wrist_mode():
    with pytest.raises(UnknownNameError, match="variant 'real'.*'true', 'planar'"):
        load_puma("real")
    with pytest.raises(UnknownNameError, match="wrist mode"):
        load_puma("true", "loose")
    with pytest.raises(UnknownNameError, match="joint 'joint9'"):
        PinocchioModel.from_urdf(puma_urdf_path("true"), locked_joints={"joint9": 0.0})


@pytest.mark.parametrize("bad", [np.zeros(6), np.zeros((3, 1)), [0.0, 0.0], "abc"])
def test_wrong_shape(bad):
    with pytest.raises(InvalidInputError, match="q must"):
        load_puma().mass_matrix(bad)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_state(value):
    model = load_puma()
    with pytest.raises(InvalidInputError, match="v contains NaN or inf at index \\[1\\]"):
        model.coriolis_matrix(np.zeros(3), np.array([0.0, value, 0.0]))


def test_wrong_external_force_shape():
    with pytest.raises(InvalidInputError, match="f_ext"):
        load_puma().forward_dynamics(np.zeros(3), np.zeros(3), np.zeros(3), f_ext=np.zeros(4))


def test_errors_are_also_builtin_types():
    assert issubclass(InvalidInputError, ValueError)
    assert issubclass(UnknownNameError, KeyError)
    assert str(UnknownNameError("unknown frame 'x'")) == "unknown frame 'x'"
