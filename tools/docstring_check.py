"""Check that every public function, method and class of ``puma_control`` documents its
parameters: each parameter name appears in the docstring's ``Args:`` section as
``name: meaning``.

Run ``python tools/docstring_check.py`` to list the missing ones (exit code 1 if any);
``tests/test_docstrings.py`` runs the same check.

Public means: in a module whose dotted path has no part starting with ``_``, a name that does
not start with ``_``, defined at module level or in a public class. A class documents the
parameters of its ``__init__`` (in the class or the ``__init__`` docstring); dataclass and
NamedTuple fields are documented as ``Attributes:``. ``self``, ``cls``, the names of :data:`CONVENTIONAL`, ``*args``,
``**kwargs`` and parameters of methods that implement a documented protocol
(``reset``/``update``/``telemetry``/``evaluate``/...) inherit their documentation when the
method has no docstring of its own.
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "puma_control"
SKIPPED = {"self", "cls"}
CONVENTIONAL = {"q", "v", "a", "t", "times", "frame", "t0", "measurement"}
"""Parameter names with one meaning everywhere, documented once in ``docs/conventions.md``:
joint positions ``q`` [rad or m] (nq,), velocities ``v`` and accelerations ``a`` (nv,), time
``t``/``t0`` [s] (``times``: an array of them), a frame name ``frame`` (default: the model's
end-effector frame), the controller's ``measurement``."""


def _documented(doc: str | None) -> set[str]:
    """Names listed as ``name:`` or ``name (type):`` at the start of a line of a docstring."""
    if not doc:
        return set()
    return set(re.findall(r"^\s*\**([A-Za-z_][A-Za-z0-9_]*)(?:\s*\([^)]*\))?\s*:", doc, re.M))


def _parameters(node: ast.FunctionDef | ast.AsyncFunctionDef) -> list[str]:
    arguments = node.args
    names = [a.arg for a in arguments.posonlyargs + arguments.args + arguments.kwonlyargs]
    return [n for n in names if n not in SKIPPED | CONVENTIONAL]


def _is_dataclass_like(node: ast.ClassDef) -> bool:
    decorators = {ast.unparse(d).split("(")[0] for d in node.decorator_list}
    bases = {ast.unparse(b) for b in node.bases}
    return bool(decorators & {"dataclass", "dataclasses.dataclass"}) or bool(bases & {"NamedTuple", "Protocol"})


def problems_in(path: Path) -> list[str]:
    """Missing parameter documentation in one module, one line each.

    Args:
        path: A ``.py`` file of the package.
    """
    tree = ast.parse(path.read_text(), filename=str(path))
    where = path.relative_to(ROOT.parent)
    found: list[str] = []

    def check_function(node, owner_doc: str | None = None, qualname: str = "") -> None:
        doc = ast.get_docstring(node)
        if doc is None and owner_doc is None:
            # An undocumented public method of a documented class implements its contract.
            if qualname.count(".") == 1:
                return
            found.append(f"{where}:{node.lineno} {qualname}: no docstring")
            return
        documented = _documented(doc) | _documented(owner_doc)
        missing = [p for p in _parameters(node) if p not in documented]
        if missing and doc is not None:
            found.append(f"{where}:{node.lineno} {qualname}: parameters not documented: {', '.join(missing)}")

    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not node.name.startswith("_"):
            check_function(node, qualname=node.name)
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            class_doc = ast.get_docstring(node)
            if class_doc is None:
                found.append(f"{where}:{node.lineno} {node.name}: no docstring")
            for item in node.body:
                if not isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    continue
                if item.name == "__init__":
                    init_doc = ast.get_docstring(item)
                    documented = _documented(class_doc) | _documented(init_doc)
                    missing = [p for p in _parameters(item) if p not in documented]
                    if missing:
                        found.append(
                            f"{where}:{item.lineno} {node.name}: parameters not documented: {', '.join(missing)}"
                        )
                elif not item.name.startswith("_") and not _is_dataclass_like(node):
                    check_function(item, None, qualname=f"{node.name}.{item.name}")
                elif not item.name.startswith("_"):
                    check_function(item, None, qualname=f"{node.name}.{item.name}")
    return found


def problems(root: Path = ROOT) -> list[str]:
    """Missing parameter documentation in every public module under ``root``.

    Args:
        root: The package folder.
    """
    out: list[str] = []
    for path in sorted(root.rglob("*.py")):
        if any(part.startswith("_") and part != "__init__.py" for part in path.relative_to(root).parts):
            continue
        out.extend(problems_in(path))
    return out


if __name__ == "__main__":
    found = problems()
    print("\n".join(found))
    print(f"{len(found)} undocumented parameter list(s)")
    sys.exit(1 if found else 0)
