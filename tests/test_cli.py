"""The puma-control command."""

from __future__ import annotations

from puma_control.cli import main
from puma_control.robots.puma_urdf import puma_urdf_string


def test_info_prints_all_four_models(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    for name in ("puma560_true_3dof", "puma560_true_6dof", "puma560_planar_3dof", "puma560_planar_6dof"):
        assert name in out
    assert "mass matrix H(qn)" in out and "wrist_center" in out and "joint6" in out
    assert "17.400" in out  # link 2's mass


def test_urdf_writes_the_generated_files(tmp_path, capsys):
    assert main(["urdf", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "puma560.urdf").read_text() == puma_urdf_string("true")
    assert (tmp_path / "puma560_planar.urdf").read_text() == puma_urdf_string("planar")
