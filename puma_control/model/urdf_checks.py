"""Checks of a URDF file before Pinocchio builds a model from it: strict XML, structure, numbers.

A file is read once, with limits on its size, parsed by a strict XML parser (no recovery, no
DTD, no entities, no network), and checked element by element so that every fault is reported
with its reason and the name of the link or joint it is in. The physical checks of masses and
inertias are in :mod:`puma_control.model.urdf_inertia`.

Limits (documented in ``docs/bad_input.md``): :data:`MAX_URDF_BYTES`, :data:`MAX_URDF_LINKS`
and :data:`MAX_URDF_ELEMENTS`. Real arms are far below them (the PUMA 560 file has 6.9 kB,
9 links and 105 elements); a file beyond them is refused before any parsing work.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from puma_control.errors import URDFError, URDFFileNotFoundError
from puma_control.model.urdf_elements import Inertial, check_link, check_materials, number, origin, required, vector

MAX_URDF_BYTES = 10_000_000
"""Largest URDF file accepted, in [bytes] (10 MB)."""

MAX_URDF_LINKS = 1000
"""Largest number of links (and of joints) accepted."""

MAX_URDF_ELEMENTS = 100_000
"""Largest number of XML elements accepted."""

MAX_URDF_MOVING_JOINTS = 100
"""Largest number of moving (not fixed) joints accepted: Pinocchio's data for a chain of n
moving joints grows as n^3 (200 take 0.9 GB and 7 s to load, 400 take 6 GB); arms and
humanoids have fewer than 70."""

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
"""The joint types of the URDF specification."""

_MOVING_WITH_LIMITS = ("revolute", "prismatic")


@dataclass
class URDFSummary:
    """What the checks read from a valid file.

    Attributes:
        robot: The robot's name.
        links: Link names in file order.
        joints: Joint name -> ``(type, parent link, child link)``.
        inertials: The links' inertial elements.
    """

    robot: str
    links: list[str] = field(default_factory=list)
    joints: dict[str, tuple[str, str, str]] = field(default_factory=dict)
    inertials: list[Inertial] = field(default_factory=list)


def read_urdf_root(path: str | Path) -> tuple[Path, etree._Element]:
    """Read ``path`` within the size limits and parse it with a strict XML parser.

    Args:
        path: The URDF file.

    Returns:
        The path and the root element.

    Raises:
        URDFFileNotFoundError: The file does not exist.
        URDFError: The file is too large, not UTF-8, not well-formed XML, has a DTD, or has too
            many elements.
    """
    file = Path(path)
    if not file.is_file():
        raise URDFFileNotFoundError(
            f"URDF file not found: {file}; check the path (relative paths start at {Path.cwd()})"
        )
    size = file.stat().st_size
    if size > MAX_URDF_BYTES:
        raise URDFError(
            f"URDF file {file} has {size} bytes, more than the limit of {MAX_URDF_BYTES}; "
            "move meshes into separate files (a robot arm's URDF is a few kB)"
        )
    data = file.read_bytes()
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise URDFError(
            f"URDF file {file} is not UTF-8 text (byte {exc.start} is 0x{data[exc.start]:02x}); save it as UTF-8"
        ) from None
    parser = etree.XMLParser(
        recover=False, resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False, remove_comments=True
    )
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        raise URDFError(f"URDF file {file} is not well-formed XML: {exc}; fix the XML (is it truncated?)") from None
    if root.getroottree().docinfo.internalDTD is not None:
        raise URDFError(f"URDF file {file} has a DOCTYPE declaration, which URDF files do not have; remove it")
    count = sum(1 for _ in root.iter())
    if count > MAX_URDF_ELEMENTS:
        raise URDFError(
            f"URDF file {file} has {count} XML elements, more than the limit of {MAX_URDF_ELEMENTS}; "
            "split the robot or remove unused elements (an arm's URDF has a few hundred)"
        )
    return file, root


def check_urdf_structure(file: Path, root: etree._Element) -> URDFSummary:
    """Check the URDF structure and every number Pinocchio reads from it.

    Args:
        file: The file the tree came from (for the messages).
        root: Its root element.

    Returns:
        What was read: names, joints and inertials.

    Raises:
        URDFError: The first fault found, with its reason and the link or joint it is in.
    """

    def fail(message: str) -> URDFError:
        return URDFError(f"invalid URDF file {file}: {message}")

    if root.tag != "robot":
        raise fail(
            f"the root element is <{root.tag}>, expected <robot>; pass a URDF file (convert SDF or xacro to URDF first)"
        )
    summary = URDFSummary(robot=required(root, "name", "<robot>", fail))
    materials = check_materials(root, fail)
    links = [child for child in root if child.tag == "link"]
    joints = [child for child in root if child.tag == "joint"]
    if not links:
        raise fail("it has no <link>, and a robot needs at least one; add the robot's <link> elements")
    if len(links) > MAX_URDF_LINKS or len(joints) > MAX_URDF_LINKS:
        raise fail(
            f"it has {len(links)} links and {len(joints)} joints, more than the limit of {MAX_URDF_LINKS}; "
            "pass a robot arm's URDF (tens of links)"
        )
    for link in links:
        name = required(link, "name", "a <link>", fail)
        if name in summary.links:
            raise fail(f"two links are named {name!r}; rename one (link names must be unique)")
        summary.links.append(name)
        check_link(link, name, summary.inertials, materials, fail)
    known_links = set(summary.links)
    for joint in joints:
        name = required(joint, "name", "a <joint>", fail)
        if name in summary.joints:
            raise fail(f"two joints are named {name!r}; rename one (joint names must be unique)")
        summary.joints[name] = _check_joint(joint, name, known_links, fail)
    moving = sum(1 for kind, _, _ in summary.joints.values() if kind != "fixed")
    if moving > MAX_URDF_MOVING_JOINTS:
        raise fail(
            f"it has {moving} moving joints, more than the limit of {MAX_URDF_MOVING_JOINTS}; "
            'fix the joints that should not move to type "fixed"'
        )
    for joint in joints:
        mimic = joint.find("mimic")
        if mimic is not None:
            target = required(mimic, "joint", f"joint {joint.get('name')!r}: <mimic>", fail)
            if target not in summary.joints:
                raise fail(
                    f"joint {joint.get('name')!r} mimics joint {target!r}, which does not exist; name an existing joint in <mimic>"
                )
            for attribute in ("multiplier", "offset"):
                number(mimic, attribute, f"joint {joint.get('name')!r}: <mimic>", fail, default=0.0)
    _check_tree(summary, fail)
    return summary


def _check_joint(joint: etree._Element, name: str, known_links: set[str], fail) -> tuple[str, str, str]:
    where = f"joint {name!r}"
    kind = required(joint, "type", where, fail)
    if kind not in JOINT_TYPES:
        raise fail(f"{where} has type {kind!r}, which is not a URDF joint type; use one of {', '.join(JOINT_TYPES)}")
    ends = []
    for end in ("parent", "child"):
        element = joint.find(end)
        if element is None:
            raise fail(f"{where} has no <{end} link=...>; add it")
        link = required(element, "link", f"{where}: <{end}>", fail)
        if link not in known_links:
            raise fail(
                f"{where} names {end} link {link!r}, which is not a <link> of the file; add that link or correct the name"
            )
        ends.append(link)
    if ends[0] == ends[1]:
        raise fail(f"{where} connects link {ends[0]!r} to itself; give it another parent or child link")
    origin(joint, where, fail)
    if joint.find("axis") is not None and kind in ("revolute", "continuous", "prismatic", "planar"):
        axis = vector(joint.find("axis"), "xyz", f"{where}: <axis>", fail)
        if math.sqrt(sum(x * x for x in axis)) < 1e-9:
            raise fail(f"{where} has a zero <axis xyz>; give the direction of the joint, e.g. '0 0 1'")
    limit = joint.find("limit")
    if limit is None and kind in _MOVING_WITH_LIMITS:
        raise fail(f"{where} is {kind} and has no <limit>; add <limit effort=... velocity=... lower=... upper=...>")
    if limit is not None:
        values = {
            key: number(limit, key, f"{where}: <limit>", fail, default=0.0 if key in ("lower", "upper") else None)
            for key in ("lower", "upper", "effort", "velocity")
        }
        if kind in _MOVING_WITH_LIMITS and values["lower"] > values["upper"]:
            raise fail(f"{where} has lower limit {values['lower']} > upper limit {values['upper']}; swap them")
        for key in ("effort", "velocity"):
            if values[key] < 0:
                raise fail(f"{where} has a negative {key} limit {values[key]}; give its magnitude, >= 0")
    dynamics = joint.find("dynamics")
    if dynamics is not None:
        for key in ("damping", "friction"):
            if number(dynamics, key, f"{where}: <dynamics>", fail, default=0.0) < 0:
                raise fail(f"{where}: <dynamics {key}> is negative; give a value >= 0")
    return kind, ends[0], ends[1]


def _check_tree(summary: URDFSummary, fail) -> None:
    """Every link but one root has exactly one parent joint, and all hang on the root."""
    parent_of: dict[str, str] = {}
    children: dict[str, list[str]] = {}
    for joint, (_, parent, child) in summary.joints.items():
        if child in parent_of:
            raise fail(
                f"link {child!r} is the child of two joints ({parent_of[child]!r} and {joint!r}); "
                "remove one of them (a URDF is a tree)"
            )
        parent_of[child] = joint
        children.setdefault(parent, []).append(child)
    roots = [link for link in summary.links if link not in parent_of]
    if not roots:
        raise fail(
            "it has no root link: every link is the child of a joint, so the joints form a cycle; "
            "remove the joint whose child is the base link"
        )
    if len(roots) > 1:
        raise fail(
            f"it has {len(roots)} root links ({', '.join(map(repr, roots[:10]))}); every link but one must be "
            "the child of a joint; connect the extra links with joints or remove them"
        )
    reached, stack = {roots[0]}, [roots[0]]
    while stack:
        for child in children.get(stack.pop(), []):
            if child not in reached:
                reached.add(child)
                stack.append(child)
    unreached = [link for link in summary.links if link not in reached]
    if unreached:
        raise fail(
            f"links {', '.join(map(repr, unreached[:10]))} are not connected to the root {roots[0]!r}: "
            "their joints form a cycle; remove a joint of the cycle"
        )
