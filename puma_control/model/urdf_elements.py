"""Checks of the elements inside a URDF ``<link>`` (inertial, visuals, collisions, materials)
and of the numbers in attributes, for :mod:`puma_control.model.urdf_checks`.

Each check takes ``fail``, a function that turns a message into the error to raise (it adds
the file name), and ``where``, the element's place in the file (``"link 'upper': <mass>"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from lxml import etree

_SHAPES = ("box", "cylinder", "sphere", "mesh")


@dataclass
class Inertial:
    """The ``<inertial>`` of one link as read from the file.

    Attributes:
        link: Name of the link.
        mass: Mass, in [kg].
        inertia: ``(ixx, ixy, ixz, iyy, iyz, izz)`` about the centre of mass, in [kg m^2].
    """

    link: str
    mass: float
    inertia: tuple[float, ...]


def check_materials(root: etree._Element, fail) -> set[str]:
    """The names of the top-level materials, each checked to have a valid colour or texture.

    Args:
        root: The ``<robot>`` element.
        fail: Makes the error from a message.
    """
    names = set()
    for material in root.findall("material"):
        name = required(material, "name", "a top-level <material>", fail)
        _check_material(material, f"material {name!r}", fail, defined=set(), top_level=True)
        names.add(name)
    return names


def _check_material(material: etree._Element, where: str, fail, *, defined: set[str], top_level: bool) -> None:
    color = material.find("color")
    if color is not None:
        text = color.get("rgba", "")
        try:
            rgba = [float(part) for part in text.split()]
        except ValueError:
            rgba = []
        if len(rgba) != 4 or not all(0.0 <= value <= 1.0 for value in rgba):
            raise fail(
                f"{where}: <color rgba={text!r}> must be four numbers in [0, 1]; give them in [0, 1] (255 is 1.0)"
            )
    elif material.find("texture") is None and (top_level or material.get("name") not in defined):
        raise fail(
            f"{where} has no <color rgba=...> or <texture> and names no top-level <material>; "
            "give it a colour or define the material"
        )


def check_link(link: etree._Element, name: str, inertials: list[Inertial], materials: set[str], fail) -> None:
    """Check a ``<link>``: its inertial (appended to ``inertials``), visuals and collisions.

    Args:
        link: The ``<link>`` element.
        name: Its name.
        inertials: Where its inertial is appended.
        materials: Names of the top-level materials.
        fail: Makes the error from a message.
    """
    where = f"link {name!r}"
    elements = link.findall("inertial")
    if len(elements) > 1:
        raise fail(f"{where} has {len(elements)} <inertial> elements; merge them into one (a link has at most one)")
    if elements:
        inertial = elements[0]
        origin(inertial, f"{where}: <inertial>", fail)
        mass_element = inertial.find("mass")
        if mass_element is None:
            raise fail(f"{where}: <inertial> has no <mass value=...>; add its mass in [kg]")
        mass = number(mass_element, "value", f"{where}: <mass>", fail)
        inertia_element = inertial.find("inertia")
        if inertia_element is None:
            raise fail(f"{where}: <inertial> has no <inertia ixx=... izz=...>; add its inertia in [kg m^2]")
        moments = tuple(
            number(inertia_element, key, f"{where}: <inertia>", fail)
            for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        )
        inertials.append(Inertial(name, mass, moments))
    for kind in ("visual", "collision"):
        for shape in link.findall(kind):
            origin(shape, f"{where}: <{kind}>", fail)
            geometry = shape.find("geometry")
            if geometry is None:
                raise fail(f"{where}: <{kind}> has no <geometry>; add one or remove the <{kind}>")
            _check_geometry(geometry, f"{where}: <{kind}>", fail)
            material = shape.find("material")
            if kind == "visual" and material is not None:
                _check_material(material, f"{where}: <visual>: <material>", fail, defined=materials, top_level=False)


def _check_geometry(geometry: etree._Element, where: str, fail) -> None:
    shapes = [child.tag for child in geometry]
    if len(shapes) != 1 or shapes[0] not in _SHAPES:
        raise fail(f"{where}: <geometry> holds {shapes}; give it exactly one of <{'>, <'.join(_SHAPES)}>")
    for box in geometry.findall("box"):
        sizes = vector(box, "size", f"{where}: <box>", fail)
        if min(sizes) < 0:
            raise fail(f"{where}: <box size> has a negative size {sizes}; give sizes >= 0")
    for element, keys in (("cylinder", ("radius", "length")), ("sphere", ("radius",))):
        for shape in geometry.findall(element):
            for key in keys:
                if number(shape, key, f"{where}: <{element}>", fail) < 0:
                    raise fail(f"{where}: <{element} {key}> is negative; give a value >= 0")
    for mesh in geometry.findall("mesh"):
        required(mesh, "filename", f"{where}: <mesh>", fail)
        if mesh.get("scale") is not None:
            vector(mesh, "scale", f"{where}: <mesh>", fail)


def required(element: etree._Element, attribute: str, where: str, fail) -> str:
    """The non-empty text of ``attribute``.

    Args:
        element: The XML element.
        attribute: Attribute name.
        where: The element's place in the file, for the message.
        fail: Makes the error from a message.
    """
    value = element.get(attribute)
    if value is None or not value.strip():
        raise fail(f"{where} has no {attribute!r} attribute; add it")
    return value


def number(element: etree._Element, attribute: str, where: str, fail, default: float | None = None) -> float:
    """``attribute`` as a finite number.

    Args:
        element: The XML element.
        attribute: Attribute name.
        where: The element's place in the file, for the message.
        fail: Makes the error from a message.
        default: Value when the attribute is absent; None makes it required.
    """
    text = element.get(attribute)
    if text is None:
        if default is None:
            raise fail(f"{where} has no {attribute!r} attribute; add it")
        return default
    try:
        value = float(text)
    except ValueError:
        raise fail(f"{where} {attribute}={text!r} is not a number; give a plain number in SI units") from None
    if not math.isfinite(value):
        raise fail(f"{where} {attribute}={text!r} is not finite; give a finite number")
    return value


def vector(element: etree._Element, attribute: str, where: str, fail, default: str | None = None) -> list[float]:
    """``attribute`` as three finite numbers.

    Args:
        element: The XML element.
        attribute: Attribute name.
        where: The element's place in the file, for the message.
        fail: Makes the error from a message.
        default: Text when the attribute is absent; None makes it required.
    """
    text = element.get(attribute, default)
    if text is None:
        raise fail(f"{where} has no {attribute!r} attribute; add it")
    parts = text.split()
    if len(parts) != 3:
        raise fail(f"{where} {attribute}={text!r} is not three numbers; give three numbers separated by spaces")
    try:
        values = [float(part) for part in parts]
    except ValueError:
        raise fail(
            f"{where} {attribute}={text!r} is not three numbers; give three numbers separated by spaces"
        ) from None
    if not all(math.isfinite(value) for value in values):
        raise fail(f"{where} {attribute}={text!r} has NaN or inf; give finite numbers")
    return values


def origin(element: etree._Element, where: str, fail) -> None:
    """Check the optional single ``<origin xyz rpy>`` child of ``element``.

    Args:
        element: The XML element.
        where: The element's place in the file, for the message.
        fail: Makes the error from a message.
    """
    origins = element.findall("origin")
    if len(origins) > 1:
        raise fail(f"{where} has {len(origins)} <origin> elements; give at most one")
    for origin in origins:
        vector(origin, "xyz", f"{where}: <origin>", fail, default="0 0 0")
        vector(origin, "rpy", f"{where}: <origin>", fail, default="0 0 0")
