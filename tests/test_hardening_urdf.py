"""Catalogue: bad URDF files. Each case edits a small valid two-joint arm (or writes a file from
scratch) and loads it with ``PinocchioModel.from_urdf``."""

from __future__ import annotations

from pathlib import Path

import pytest
from test_hardening_catalogue import Case, case_ids, check_case

from puma_control import PinocchioModel
from puma_control.errors import (
    InvalidInputError,
    PhysicalConsistencyWarning,
    UnknownNameError,
    URDFError,
    URDFFileNotFoundError,
)

ARM = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.042" ixy="0" ixz="0" iyy="0.042" iyz="0" izz="0.001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.5"/></geometry>
    </visual>
  </link>
  <link name="fore">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.013" ixy="0" ixz="0" iyy="0.013" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.03" length="0.4"/></geometry>
    </visual>
  </link>
  <link name="ee"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="50" velocity="5"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="fore"/>
    <child link="ee"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>
</robot>
"""

UPPER_INERTIA = '<inertia ixx="0.042" ixy="0" ixz="0" iyy="0.042" iyz="0" izz="0.001"/>'
SHOULDER_LIMIT = '<limit lower="-3" upper="3" effort="100" velocity="5"/>'
SHOULDER = '<joint name="shoulder" type="revolute">'


def write(tmp_path: Path, text: str | bytes, name: str = "arm.urdf") -> Path:
    """Write ``text`` to ``tmp_path / name``."""
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


def load_edited(*replacements: tuple[str, str], **options):
    """An action that loads ``ARM`` with each ``(old, new)`` replaced once (``old`` must occur)."""

    def action(tmp_path: Path):
        text = ARM
        for old, new in replacements:
            assert old in text, old
            text = text.replace(old, new, 1)
        return PinocchioModel.from_urdf(write(tmp_path, text), **options)

    return action


def load_text(text: str | bytes, **options):
    """An action that loads a URDF file with exactly ``text``."""
    return lambda tmp_path: PinocchioModel.from_urdf(write(tmp_path, text), **options)


def _chain(links: int, kind: str = "fixed") -> str:
    limit = '<limit lower="-1" upper="1" effort="1" velocity="1"/>' if kind == "revolute" else ""
    body = ['<robot name="long">', '<link name="l0"/>']
    for i in range(1, links):
        body.append(
            f'<link name="l{i}"/><joint name="j{i}" type="{kind}"><parent link="l{i - 1}"/><child link="l{i}"/>'
            f"{limit}</joint>"
        )
    return "\n".join([*body, "</robot>"])


def _many_elements(count: int) -> str:
    visuals = '<visual><geometry><sphere radius="0.1"/></geometry></visual>' * (count // 3)
    return f'<robot name="heavy"><link name="a">{visuals}</link></robot>'


def _load_big_file(tmp_path: Path):
    path = tmp_path / "big.urdf"
    path.write_text(ARM.replace("</robot>", "<!--" + "x" * 10_000_001 + "--></robot>"))
    return PinocchioModel.from_urdf(path)


_BILLION_LAUGHS = (
    '<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;">]>'
    '<robot name="&b;"><link name="base"/></robot>'
)

CASES = [
    Case(
        "file does not exist",
        lambda p: PinocchioModel.from_urdf(p / "nope.urdf"),
        URDFFileNotFoundError,
        "not found",
        remedy="check the path (relative paths start at",
    ),
    Case(
        "path is a folder",
        lambda p: PinocchioModel.from_urdf(p),
        URDFFileNotFoundError,
        "not found",
        remedy="check the path (relative paths start at",
    ),
    Case("empty file", load_text(""), URDFError, "not well-formed XML", remedy="fix the XML (is it truncated?)"),
    Case(
        "truncated XML (half the file)",
        load_text(ARM[: len(ARM) // 2]),
        URDFError,
        "not well-formed XML",
        remedy="fix the XML (is it truncated?)",
    ),
    Case(
        "truncated XML (last tag cut)",
        load_text(ARM[:-5]),
        URDFError,
        "not well-formed XML",
        remedy="fix the XML (is it truncated?)",
    ),
    Case(
        "undefined entity",
        load_edited(('name="two_link"', 'name="&arm;"')),
        URDFError,
        "Entity 'arm' not defined",
        remedy="fix the XML (is it truncated?)",
    ),
    Case(
        "DOCTYPE with nested entities (billion laughs)",
        load_text(_BILLION_LAUGHS),
        URDFError,
        "DOCTYPE",
        remedy="remove it",
    ),
    Case(
        "Latin-1 byte in a name (not UTF-8)",
        load_text(ARM.encode().replace(b"upper", b"\xfcpper")),
        URDFError,
        "not UTF-8",
        remedy="save it as UTF-8",
    ),
    Case("UTF-16 file", load_text(ARM.encode("utf-16")), URDFError, "not UTF-8", remedy="save it as UTF-8"),
    Case("binary garbage", load_text(bytes(range(256)) * 4), URDFError, "not UTF-8", remedy="save it as UTF-8"),
    Case(
        "plain text, not XML",
        load_text("robot: two_link\n"),
        URDFError,
        "not well-formed XML",
        remedy="fix the XML (is it truncated?)",
    ),
    Case(
        "root element is not <robot>",
        load_text('<sdf version="1.6"><model name="m"/></sdf>'),
        URDFError,
        "root element is <sdf>",
        remedy="pass a URDF file",
    ),
    Case(
        "<robot> without a name",
        load_edited(('<robot name="two_link">', "<robot>")),
        URDFError,
        "<robot> has no 'name'",
        remedy="add it",
    ),
    Case(
        "robot with no link",
        load_text('<robot name="empty"/>'),
        URDFError,
        "no <link>",
        remedy="add the robot's <link> elements",
    ),
    Case(
        "link without a name",
        load_edited(('<link name="ee"/>', "<link/>")),
        URDFError,
        "a <link> has no 'name'",
        remedy="add it",
    ),
    Case(
        "link with an empty name",
        load_edited(('<link name="ee"/>', '<link name=""/>')),
        URDFError,
        "has no 'name'",
        remedy="add it",
    ),
    Case(
        "duplicate link name",
        load_edited(('<link name="ee"/>', '<link name="ee"/><link name="ee"/>')),
        URDFError,
        "two links are named 'ee'",
        remedy="rename one (link names must be unique)",
    ),
    Case(
        "duplicate joint name",
        load_edited(('<joint name="elbow"', '<joint name="shoulder"')),
        URDFError,
        "two joints are named 'shoulder'",
        remedy="rename one (joint names must be unique)",
    ),
    Case(
        "joint without a name",
        load_edited(('<joint name="tool" type="fixed">', '<joint type="fixed">')),
        URDFError,
        "a <joint> has no 'name'",
        remedy="add it",
    ),
    Case(
        "joint without a type",
        load_edited(('name="tool" type="fixed"', 'name="tool"')),
        URDFError,
        "joint 'tool' has no 'type'",
        remedy="add it",
    ),
    Case(
        "unknown joint type",
        load_edited(('type="revolute"', 'type="spinning"')),
        URDFError,
        "type 'spinning', which is not a URDF joint type",
        remedy="use one of revolute, continuous, prismatic, fixed, floating, planar",
    ),
    Case(
        "joint without <parent>",
        load_edited(('<parent link="fore"/>', "")),
        URDFError,
        "joint 'tool' has no <parent",
        remedy="add it",
    ),
    Case(
        "joint without <child>",
        load_edited(('<child link="ee"/>', "")),
        URDFError,
        "joint 'tool' has no <child",
        remedy="add it",
    ),
    Case(
        "<parent> without link attribute",
        load_edited(('<parent link="fore"/>', "<parent/>")),
        URDFError,
        "<parent> has no 'link'",
        remedy="add it",
    ),
    Case(
        "child link does not exist",
        load_edited(('<child link="ee"/>', '<child link="tool0"/>')),
        URDFError,
        "child link 'tool0', which is not a <link>",
        remedy="add that link or correct the name",
    ),
    Case(
        "parent link does not exist",
        load_edited(('<parent link="fore"/>', '<parent link="forearm"/>')),
        URDFError,
        "parent link 'forearm'",
        remedy="add that link or correct the name",
    ),
    Case(
        "joint connects a link to itself",
        load_edited(('<child link="ee"/>', '<child link="fore"/>')),
        URDFError,
        "connects link 'fore' to itself",
        remedy="give it another parent or child link",
    ),
    Case(
        "link is the child of two joints",
        load_edited(('<child link="ee"/>', '<child link="upper"/>')),
        URDFError,
        "link 'upper' is the child of two joints",
        remedy="remove one of them",
    ),
    Case(
        "joints form a cycle beside the root",
        load_edited(('<parent link="base"/>', '<parent link="fore"/>')),
        URDFError,
        "not connected to the root 'base'",
        remedy="remove a joint of the cycle",
    ),
    Case(
        "joints form a cycle through every link (no root)",
        load_edited(
            ("</robot>", '<joint name="loop" type="fixed"><parent link="ee"/><child link="base"/></joint></robot>')
        ),
        URDFError,
        "no root link",
        remedy="remove the joint whose child is the base link",
    ),
    Case(
        "two root links (a link not attached)",
        load_edited(('<link name="ee"/>', '<link name="ee"/><link name="camera"/>')),
        URDFError,
        "2 root links",
        remedy="connect the extra links with joints or remove them",
    ),
    Case(
        "revolute joint without <limit>",
        load_edited((SHOULDER_LIMIT, "")),
        URDFError,
        "is revolute and has no <limit>",
        remedy="add <limit effort=... velocity=... lower=... upper=...>",
    ),
    Case(
        "lower limit above upper limit",
        load_edited((SHOULDER_LIMIT, '<limit lower="3" upper="-3" effort="100" velocity="5"/>')),
        URDFError,
        "joint 'shoulder' has lower limit 3.0 > upper limit -3.0",
        remedy="swap them",
    ),
    Case(
        "negative effort limit",
        load_edited(('effort="100"', 'effort="-100"')),
        URDFError,
        "negative effort limit",
        remedy="give its magnitude, >= 0",
    ),
    Case(
        "negative velocity limit",
        load_edited(('effort="100" velocity="5"', 'effort="100" velocity="-5"')),
        URDFError,
        "negative velocity limit",
        remedy="give its magnitude, >= 0",
    ),
    Case(
        "NaN limit",
        load_edited(('upper="3"', 'upper="nan"')),
        URDFError,
        "upper='nan' is not finite",
        remedy="give a finite number",
    ),
    Case(
        "infinite limit",
        load_edited(('lower="-3"', 'lower="-inf"')),
        URDFError,
        "lower='-inf' is not finite",
        remedy="give a finite number",
    ),
    Case(
        "limit that is not a number",
        load_edited(('upper="3"', 'upper="three"')),
        URDFError,
        "upper='three' is not a number",
        remedy="give a plain number in SI units",
    ),
    Case(
        "limit with a unit",
        load_edited(('velocity="5"', 'velocity="5rad/s"')),
        URDFError,
        "is not a number",
        remedy="give a plain number in SI units",
    ),
    Case(
        "zero joint axis",
        load_edited(('<axis xyz="0 1 0"/>', '<axis xyz="0 0 0"/>')),
        URDFError,
        "joint 'shoulder' has a zero <axis xyz>",
        remedy="give the direction of the joint",
    ),
    Case(
        "NaN in a joint axis",
        load_edited(('<axis xyz="0 1 0"/>', '<axis xyz="0 nan 0"/>')),
        URDFError,
        "<axis> xyz='0 nan 0' has NaN or inf",
        remedy="give finite numbers",
    ),
    Case(
        "infinite joint axis",
        load_edited(('<axis xyz="0 1 0"/>', '<axis xyz="0 inf 0"/>')),
        URDFError,
        "has NaN or inf",
        remedy="give finite numbers",
    ),
    Case(
        "axis with two numbers",
        load_edited(('<axis xyz="0 1 0"/>', '<axis xyz="0 1"/>')),
        URDFError,
        "is not three numbers",
        remedy="give three numbers separated by spaces",
    ),
    Case(
        "NaN in a joint origin",
        load_edited(('<origin xyz="0 0 0.5"', '<origin xyz="0 nan 0.5"')),
        URDFError,
        "joint 'elbow': <origin> xyz='0 nan 0.5' has NaN or inf",
        remedy="give finite numbers",
    ),
    Case(
        "infinite rpy in a joint origin",
        load_edited(('<origin xyz="0 0 0.5" rpy="0 0 0"', '<origin xyz="0 0 0.5" rpy="0 inf 0"')),
        URDFError,
        "rpy='0 inf 0' has NaN or inf",
        remedy="give finite numbers",
    ),
    Case(
        "origin with four numbers",
        load_edited(('<origin xyz="0 0 0.5"', '<origin xyz="0 0 0.5 1"')),
        URDFError,
        "is not three numbers",
        remedy="give three numbers separated by spaces",
    ),
    Case(
        "two <origin> in one joint",
        load_edited(('<axis xyz="0 1 0"/>', '<origin xyz="1 0 0"/><axis xyz="0 1 0"/>')),
        URDFError,
        "joint 'shoulder' has 2 <origin> elements",
        remedy="give at most one",
    ),
    Case(
        "NaN in an inertial origin",
        load_edited(('<origin xyz="0 0 0.25" rpy="0 0 0"/>', '<origin xyz="nan 0 0.25"/>')),
        URDFError,
        "link 'upper': <inertial>: <origin>",
        remedy="give finite numbers",
    ),
    Case(
        "negative mass",
        load_edited(('<mass value="2.0"/>', '<mass value="-2.0"/>')),
        URDFError,
        "link 'upper': mass -2.0 kg is negative",
        remedy="correct its <inertial>",
    ),
    Case(
        "NaN mass",
        load_edited(('<mass value="2.0"/>', '<mass value="nan"/>')),
        URDFError,
        "link 'upper': <mass> value='nan' is not finite",
        remedy="give a finite number",
    ),
    Case(
        "infinite mass",
        load_edited(('<mass value="2.0"/>', '<mass value="1e999"/>')),
        URDFError,
        "is not finite",
        remedy="give a finite number",
    ),
    Case(
        "mass that is not a number",
        load_edited(('<mass value="2.0"/>', '<mass value="heavy"/>')),
        URDFError,
        "value='heavy' is not a number",
        remedy="give a plain number in SI units",
    ),
    Case(
        "<inertial> without <mass>",
        load_edited(('<mass value="2.0"/>', "")),
        URDFError,
        "link 'upper': <inertial> has no <mass",
        remedy="add its mass in [kg]",
    ),
    Case(
        "<inertial> without <inertia>",
        load_edited((UPPER_INERTIA, "")),
        URDFError,
        "link 'upper': <inertial> has no <inertia",
        remedy="add its inertia in [kg m^2]",
    ),
    Case(
        "<inertia> without izz", load_edited((' izz="0.001"', "")), URDFError, "<inertia> has no 'izz'", remedy="add it"
    ),
    Case(
        "NaN moment of inertia",
        load_edited(('ixx="0.042"', 'ixx="nan"')),
        URDFError,
        "ixx='nan' is not finite",
        remedy="give a finite number",
    ),
    Case(
        "negative moment of inertia",
        load_edited(('ixx="0.042"', 'ixx="-0.042"')),
        URDFError,
        "link 'upper': inertia has principal moments",
        remedy="correct its <inertial>",
    ),
    Case(
        "inertia not positive semi-definite (large product)",
        load_edited(('ixy="0"', 'ixy="0.5"')),
        URDFError,
        "a negative one is impossible",
        remedy="correct its <inertial>",
    ),
    Case(
        "moments breaking the triangle inequality",
        load_edited(('izz="0.001"', 'izz="0.2"')),
        URDFError,
        "link 'upper': principal moments",
        remedy="correct its <inertial>, or load with strict_inertia=False to accept it with a warning",
    ),
    Case(
        "triangle inequality broken, strict_inertia=False",
        load_edited(('izz="0.001"', 'izz="0.2"'), strict_inertia=False),
        PhysicalConsistencyWarning,
        "break the triangle inequality",
        remedy="correct its <inertial> if it should be a rigid body",
    ),
    Case(
        "rotational inertia on a massless link",
        load_edited(('<mass value="2.0"/>', '<mass value="0"/>')),
        URDFError,
        "zero mass with a rotational inertia",
        remedy="correct its <inertial>, or load with strict_inertia=False to accept it with a warning",
    ),
    Case(
        "inertia on a massless link, strict_inertia=False",
        load_edited(('<mass value="2.0"/>', '<mass value="0"/>'), strict_inertia=False),
        PhysicalConsistencyWarning,
        "zero mass with a rotational inertia",
        remedy="correct its <inertial> if it should be a rigid body",
    ),
    Case(
        "every mass and inertia zero",
        load_edited(
            ('<mass value="2.0"/>', '<mass value="0"/>'),
            ('<mass value="1.0"/>', '<mass value="0"/>'),
            (UPPER_INERTIA, '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'),
            (
                'ixx="0.013" ixy="0" ixz="0" iyy="0.013" iyz="0" izz="0.0005"',
                'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"',
            ),
        ),
        URDFError,
        "mass matrix at the neutral configuration is singular",
        remedy="give the links after it an <inertial>",
    ),
    Case(
        "a joint that moves no mass",
        load_edited(
            ('<mass value="1.0"/>', '<mass value="0"/>'),
            (
                'ixx="0.013" ixy="0" ixz="0" iyy="0.013" iyz="0" izz="0.0005"',
                'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"',
            ),
        ),
        URDFError,
        "joint 'elbow': that joint moves no mass",
        remedy="give the links after it an <inertial>",
    ),
    Case(
        "two <inertial> in one link",
        load_edited(("<inertial>", "<inertial><mass value='1'/></inertial><inertial>")),
        URDFError,
        "link 'upper' has 2 <inertial>",
        remedy="merge them into one",
    ),
    Case(
        "negative joint damping",
        load_edited(('damping="0.1"', 'damping="-0.1"')),
        URDFError,
        "<dynamics damping> is negative",
        remedy="give a value >= 0",
    ),
    Case(
        "NaN joint friction",
        load_edited(('friction="0.0"', 'friction="nan"')),
        URDFError,
        "friction='nan' is not finite",
        remedy="give a finite number",
    ),
    Case(
        "mimic of a joint that does not exist",
        load_edited(('<axis xyz="0 1 0"/>', '<axis xyz="0 1 0"/><mimic joint="wrist"/>')),
        URDFError,
        "mimics joint 'wrist', which does not exist",
        remedy="name an existing joint in <mimic>",
    ),
    Case(
        "negative box size",
        load_edited(('size="0.05 0.05 0.5"', 'size="0.05 -0.05 0.5"')),
        URDFError,
        "<box size> has a negative size",
        remedy="give sizes >= 0",
    ),
    Case(
        "NaN box size",
        load_edited(('size="0.05 0.05 0.5"', 'size="nan 0.05 0.5"')),
        URDFError,
        "has NaN or inf",
        remedy="give finite numbers",
    ),
    Case(
        "negative cylinder radius",
        load_edited(('radius="0.03"', 'radius="-0.03"')),
        URDFError,
        "<cylinder radius> is negative",
        remedy="give a value >= 0",
    ),
    Case(
        "<visual> without <geometry>",
        load_edited(('<geometry><box size="0.05 0.05 0.5"/></geometry>', "")),
        URDFError,
        "<visual> has no <geometry>",
        remedy="add one or remove the <visual>",
    ),
    Case(
        "mesh without filename",
        load_edited(('<box size="0.05 0.05 0.5"/>', "<mesh/>")),
        URDFError,
        "<mesh> has no 'filename'",
        remedy="add it",
    ),
    Case(
        "mesh scale with NaN",
        load_edited(('<box size="0.05 0.05 0.5"/>', '<mesh filename="a.stl" scale="1 nan 1"/>')),
        URDFError,
        "scale='1 nan 1'",
        remedy="give finite numbers",
    ),
    Case(
        "<geometry> with an unknown shape",
        load_edited(('<box size="0.05 0.05 0.5"/>', '<capsule radius="0.1" length="0.5"/>')),
        URDFError,
        "<geometry> holds",
        remedy="give it exactly one of <box>, <cylinder>, <sphere>, <mesh>",
    ),
    Case(
        "<geometry> with two shapes",
        load_edited(('<box size="0.05 0.05 0.5"/>', '<box size="1 1 1"/><sphere radius="1"/>')),
        URDFError,
        "<geometry> holds",
        remedy="give it exactly one of <box>, <cylinder>, <sphere>, <mesh>",
    ),
    Case(
        "visual material that is not defined",
        load_edited(
            (
                '<geometry><box size="0.05 0.05 0.5"/></geometry>',
                '<geometry><box size="0.05 0.05 0.5"/></geometry><material name="steel"/>',
            )
        ),
        URDFError,
        "names no top-level <material>",
        remedy="give it a colour or define the material",
    ),
    Case(
        "colour outside [0, 1]",
        load_edited(
            (
                '<geometry><box size="0.05 0.05 0.5"/></geometry>',
                '<geometry><box size="0.05 0.05 0.5"/></geometry><material name="red"><color rgba="255 0 0 1"/></material>',
            )
        ),
        URDFError,
        "must be four numbers in [0, 1]",
        remedy="give them in [0, 1]",
    ),
    Case(
        "top-level material without colour",
        load_edited(('<link name="base"/>', '<material name="steel"/><link name="base"/>')),
        URDFError,
        "material 'steel' has no <color",
        remedy="give it a colour or define the material",
    ),
    Case(
        "<limit> without effort",
        load_edited(('effort="100" ', "")),
        URDFError,
        "<limit> has no 'effort'",
        remedy="add it",
    ),
    Case(
        "file over 10 MB",
        _load_big_file,
        URDFError,
        "more than the limit of 10000000",
        remedy="move meshes into separate files",
    ),
    Case(
        "1001 links",
        load_text(_chain(1001)),
        URDFError,
        "more than the limit of 1000",
        remedy="pass a robot arm's URDF",
    ),
    Case(
        "101 moving joints",
        load_text(_chain(102, "revolute")),
        URDFError,
        "101 moving joints, more than the limit of 100",
        remedy='fix the joints that should not move to type "fixed"',
    ),
    Case(
        "over 100 000 XML elements",
        load_text(_many_elements(100_005)),
        URDFError,
        "more than the limit of 100000",
        remedy="split the robot or remove unused elements",
    ),
    Case(
        "no moving joint",
        load_edited(
            ('name="shoulder" type="revolute"', 'name="shoulder" type="fixed"'),
            ('name="elbow" type="revolute"', 'name="elbow" type="fixed"'),
        ),
        URDFError,
        "has no moving joint",
        remedy="give it a revolute or prismatic joint",
    ),
    Case(
        "every joint locked",
        load_edited(locked_joints={"shoulder": 0.0, "elbow": 0.0}),
        URDFError,
        "has no moving joint",
        remedy="give it a revolute or prismatic joint",
    ),
    Case(
        "locked joint that does not exist",
        load_edited(locked_joints={"wrist": 0.0}),
        UnknownNameError,
        "unknown joint 'wrist'",
        remedy="use one of the known joints",
    ),
    Case(
        "locked joint at NaN",
        load_edited(locked_joints={"elbow": float("nan")}),
        InvalidInputError,
        "locked joint 'elbow'",
        remedy="pass a finite number",
    ),
    Case(
        "locked joint at a string",
        load_edited(locked_joints={"elbow": "up"}),
        InvalidInputError,
        "locked joint 'elbow'",
        remedy="pass a plain number in SI units",
    ),
    Case(
        "end-effector frame that does not exist",
        load_edited(ee_frame="tool0"),
        UnknownNameError,
        "unknown frame 'tool0'",
        remedy="use one of the known frames",
    ),
    Case(
        "planar joint (3 DOF; continuous joints are supported)",
        load_edited(('name="elbow" type="revolute"', 'name="elbow" type="planar"')),
        InvalidInputError,
        "only fixed-base arms of 1-DOF joints",
        remedy="lock the joint (locked_joints=...), or load the robot without its floating base",
    ),
    Case(
        "floating joint",
        load_edited(('name="tool" type="fixed"', 'name="tool" type="floating"')),
        InvalidInputError,
        "only fixed-base arms",
        remedy="lock the joint (locked_joints=...), or load the robot without its floating base",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_urdf(case, tmp_path):
    check_case(case, tmp_path)
