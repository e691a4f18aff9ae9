"""The module dependency graph of the ``puma_control`` package, and its layering rules.

Run ``python tools/import_graph.py`` to print, for each module, the package modules it imports
(static ``import``/``from`` statements, including those inside functions; those under
``if TYPE_CHECKING:`` name types only and are left out), the graph between
the package's sub-packages, and any violation of the rules below (exit code 1 if there is
one). ``tests/test_layering.py`` checks the same rules.

Rules:
- no import cycle between modules;
- the core (every sub-package but ``report`` and ``cli``) never imports the report layer;
- the sub-package rules of :data:`FORBIDDEN`: controllers see robots only through the
  ``RobotModel`` protocol, models never import controllers, and so on;
- no module longer than :data:`MAX_MODULE_LINES` lines (one concept per module).
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterable
from pathlib import Path

PACKAGE = "puma_control"
ROOT = Path(__file__).resolve().parent.parent / PACKAGE
REPORT_LAYER = ("report", "cli")
"""Sub-packages of the report layer: the source report's studies, the runner and the command."""

PINOCCHIO_BACKEND = tuple(f"model.pinocchio_{part}" for part in ("model", "base", "frames", "inertials"))
"""The modules of the Pinocchio backend, which controllers must not import (they see the protocol)."""

FORBIDDEN: dict[str, tuple[str, ...]] = {
    "model": ("controllers", "simulation", "environment", "analysis", "viz", "robots"),
    "trajectories": ("model", "robots", "controllers", "simulation", "environment", "analysis", "viz"),
    "controllers": ("simulation", "environment", "robots", "analysis", "viz", *PINOCCHIO_BACKEND),
    "environment": ("controllers", "simulation", "robots", "analysis", "viz"),
    "simulation": ("robots", "analysis", "viz", "controllers.computed_torque"),
    "analysis": ("controllers", "robots", "viz"),
}
"""For a core sub-package, the sub-packages (or ``package.module``) it must not import."""


MAX_MODULE_LINES = 300
"""The longest a module may be, in lines (all lines: code, docstrings, comments, blanks)."""


def module_name(path: Path, root: Path = ROOT) -> str:
    """Dotted module name of a file of the package.

    Args:
        path: A ``.py`` file under ``root``.
        root: The package folder.
    """
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _runtime_nodes(tree: ast.AST) -> list[ast.AST]:
    """Every node of a syntax tree except those under ``if TYPE_CHECKING:``, whose imports
    only name types for the checker and create no dependency at run time."""
    out: list[ast.AST] = []
    stack = [tree]
    while stack:
        node = stack.pop()
        out.append(node)
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and ast.unparse(child.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING"):
                stack.extend(child.orelse)
                continue
            stack.append(child)
    return out


def _imported(tree: ast.AST, current: str, is_package: bool) -> set[str]:
    """Package modules named by the run-time import statements of one module's syntax tree."""
    found: set[str] = set()
    for node in _runtime_nodes(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name.startswith(PACKAGE))
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative import: resolve against the current package
                base = current.split(".") if is_package else current.split(".")[:-1]
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith(PACKAGE):
                found.add(target)
                # `from pkg import module` names a module too
                found.update(f"{target}.{alias.name}" for alias in node.names)
    return found


def import_graph(root: Path = ROOT) -> dict[str, set[str]]:
    """Module -> the package modules it imports, for every module under ``root``.

    Args:
        root: The package folder.
    """
    files = sorted(root.rglob("*.py"))
    modules = {module_name(f, root): f for f in files}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        targets = _imported(tree, name, path.name == "__init__.py")
        graph[name] = {t for t in targets if t in modules and t != name}
    return graph


def subpackage(module: str) -> str:
    """The sub-package of a module (``puma_control.model.task_space`` -> ``model``); top-level
    modules (``errors``, ``validation``) name themselves, the package root is ``""``.

    Args:
        module: Dotted module name.
    """
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Import cycles of a module graph (each as a list of modules, first repeated last),
    ignoring a package's imports of its own sub-modules' re-exports through ``__init__``.

    Args:
        graph: Module -> imported modules, as from :func:`import_graph`.
    """

    def edges(module: str) -> Iterable[str]:
        # A package's __init__ importing its own children is how packages re-export; a child
        # importing its parent package is then the only way to close a loop, and counts.
        return (t for t in graph[module] if not t.startswith(module + "."))

    found: list[list[str]] = []
    state: dict[str, int] = {}  # 1: on the stack, 2: done
    stack: list[str] = []

    def visit(module: str) -> None:
        state[module] = 1
        stack.append(module)
        for target in edges(module):
            if state.get(target) == 1:
                found.append(stack[stack.index(target) :] + [target])
            elif target not in state:
                visit(target)
        stack.pop()
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module)
    return found


def violations(graph: dict[str, set[str]]) -> list[str]:
    """Every broken rule of the module docstring, one sentence each.

    Args:
        graph: Module -> imported modules, as from :func:`import_graph`.
    """
    out = [f"import cycle: {' -> '.join(c)}" for c in cycles(graph)]
    for module, targets in sorted(graph.items()):
        layer = subpackage(module)
        for target in sorted(targets):
            target_layer = subpackage(target)
            if layer not in REPORT_LAYER and target_layer in REPORT_LAYER:
                out.append(f"core module {module} imports the report layer: {target}")
            for banned in FORBIDDEN.get(layer, ()):
                if (
                    target_layer == banned
                    or target == f"{PACKAGE}.{banned}"
                    or target.startswith(f"{PACKAGE}.{banned}.")
                ):
                    out.append(f"{module} imports {target} ({layer} must not import {banned})")
    return out


def layer_graph(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    """Sub-package -> the other sub-packages it imports.

    Args:
        graph: Module -> imported modules, as from :func:`import_graph`.
    """
    out: dict[str, set[str]] = {}
    for module, targets in graph.items():
        out.setdefault(subpackage(module) or PACKAGE, set()).update(
            subpackage(t) or PACKAGE for t in targets if subpackage(t) != subpackage(module)
        )
    return out


def layer_of(module: str) -> str:
    """The layer of a module: ``"cli"``, ``"report"`` or ``"core"``.

    Args:
        module: Dotted module name.
    """
    part = subpackage(module)
    return part if part in REPORT_LAYER else "core"


def lines_of_code(root: Path = ROOT) -> dict[str, int]:
    """Non-blank lines per layer (``core``, ``report``, ``cli``), for the package under ``root``.

    Args:
        root: The package folder.
    """
    counts = {"core": 0, "report": 0, "cli": 0}
    for path in root.rglob("*.py"):
        counts[layer_of(module_name(path, root))] += sum(1 for line in path.read_text().splitlines() if line.strip())
    return counts


def module_lengths(root: Path = ROOT) -> dict[str, int]:
    """Module -> its length in lines, longest first, for every module under ``root``.

    Args:
        root: The package folder.
    """
    lengths = {module_name(p, root): len(p.read_text().splitlines()) for p in root.rglob("*.py")}
    return dict(sorted(lengths.items(), key=lambda item: (-item[1], item[0])))


def oversized(lengths: dict[str, int], limit: int = MAX_MODULE_LINES) -> list[str]:
    """One sentence for each module longer than ``limit`` lines.

    Args:
        lengths: Module -> length in lines, as from :func:`module_lengths`.
        limit: The longest allowed, in lines.
    """
    return [
        f"module {module} has {n} lines (more than {limit}): split it by concept"
        for module, n in lengths.items()
        if n > limit
    ]


def main() -> int:
    """Print the graphs and the violations; exit code 1 if there is a violation."""
    graph = import_graph()
    short = len(PACKAGE) + 1
    print("== sub-packages (-> what each imports)")
    for layer, targets in sorted(layer_graph(graph).items()):
        kind = "report" if layer in REPORT_LAYER else "core"
        print(f"  {layer:13s} [{kind:6s}] -> {', '.join(sorted(targets)) or '-'}")
    print("== modules")
    for module, targets in sorted(graph.items()):
        print(f"  {module[short:] or PACKAGE} -> {', '.join(sorted(t[short:] for t in targets)) or '-'}")
    lengths = module_lengths()
    print(f"== largest modules: {', '.join(f'{name[short:]} ({n} lines)' for name, n in list(lengths.items())[:5])}")
    print(f"== lines of code (non-blank): {lines_of_code()}")
    found = violations(graph) + oversized(lengths)
    print(f"== {len(found)} violation(s)")
    for line in found:
        print(f"  {line}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
