"""The any-arm table: every study of :mod:`puma_control.report.arm_studies` on every arm of
the catalogue, and its Markdown form (``puma-control arms``)."""

from __future__ import annotations

from collections.abc import Sequence

from puma_control.errors import InvalidInputError, ModelError, PumaControlError, unknown_name
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.report.arm_studies import (
    RUNNERS,
    STUDIES,
    adaptive,
    computed_torque,
    hybrid_force,
    impedance_hold,
    impedance_wall,
    push_direction,
    robust,
)
from puma_control.robots.catalogue import ARMS, load_arm

__all__ = [
    "STUDIES",
    "adaptive",
    "arm_table",
    "check_arm_for_study",
    "computed_torque",
    "hybrid_force",
    "impedance_hold",
    "impedance_wall",
    "markdown_table",
    "push_direction",
    "robust",
    "run_arm_study",
]


def check_arm_for_study(model: PinocchioModel, study: str) -> None:
    """Raise a package error saying why ``model`` cannot run ``study``.

    Args:
        model: The arm.
        study: A name of :data:`STUDIES`.
    """
    if study not in RUNNERS:
        raise unknown_name("study", study, list(STUDIES))
    if study.startswith(("impedance", "hybrid")) and model.nv < 3:
        raise InvalidInputError(
            f"{model.name!r} has {model.nv} joints; the task-space study {study!r} needs at least 3 "
            "(a position task in 3-D)"
        )


def run_arm_study(model: PinocchioModel, study: str, quick: bool = False) -> dict[str, float]:
    """Run one study on one arm; a diverged run is reported as ``{"diverged_at_s": t}``.

    Args:
        model: The arm, with a ``"start"`` named configuration.
        study: A name of :data:`STUDIES`.
        quick: Shorter runs (tests).
    """
    check_arm_for_study(model, study)
    if "start" not in model.named_configurations:
        raise ModelError(f"{model.name!r} has no 'start' configuration; load it with load_arm()")
    from puma_control.errors import SimulationDivergedError

    try:
        return RUNNERS[study](model, quick)
    except SimulationDivergedError as exc:
        return {"diverged_at_s": float(exc.time)}


def arm_table(
    robots: Sequence[str] = tuple(ARMS), studies: Sequence[str] = STUDIES, quick: bool = False, progress=None
) -> dict[str, dict[str, dict[str, float]]]:
    """Every study on every arm: ``table[robot][study] -> metrics``.

    Args:
        robots: Catalogue names or URDF paths.
        studies: Names of :data:`STUDIES`.
        quick: Shorter runs.
        progress: Optional callable ``(robot, study)`` called before each run.
    """
    table: dict[str, dict[str, dict[str, float]]] = {}
    for robot in robots:
        model = load_arm(robot)
        table[robot] = {}
        for study in studies:
            if progress is not None:
                progress(robot, study)
            try:
                table[robot][study] = run_arm_study(model, study, quick)
            except PumaControlError as exc:
                table[robot][study] = {"error": str(exc)}  # type: ignore[dict-item]
    return table


def _cell(metrics: dict[str, float]) -> str:
    if "error" in metrics:
        return "n/a"
    if "diverged_at_s" in metrics:
        return f"diverged at {metrics['diverged_at_s']:.3g} s"
    parts = []
    for key, value in metrics.items():
        if key == "wall_force_N":
            continue
        unit = key.rsplit("_", 1)[-1]
        shown = {"rad": f"{value:.2e} rad", "m": f"{value * 1e3:.3g} mm", "N": f"{value:+.3f} N"}.get(
            unit, f"{value:.3g} %"
        )
        parts.append(shown)
    return ", ".join(parts)


def markdown_table(table: dict[str, dict[str, dict[str, float]]]) -> str:
    """The table as Markdown: one row per arm, one column per study.

    Args:
        table: As returned by :func:`arm_table`.
    """
    studies = list(next(iter(table.values())).keys()) if table else []
    heads = {
        "computed_torque": "computed torque: RMS",
        "adaptive": "adaptive: RMS",
        "robust": "robust: RMS",
        "impedance_hold": "impedance hold 10 s: flange error, joint drift",
        "impedance_wall": "impedance wall: force vs K depth",
        "hybrid_force": "hybrid force 10 N: error",
    }
    lines = ["| arm (nq, nv) | " + " | ".join(heads.get(s, s) for s in studies) + " |"]
    lines.append("|---" * (len(studies) + 1) + "|")
    for robot, row in table.items():
        model = load_arm(robot)
        lines.append(f"| {robot} ({model.nq}, {model.nv}) | " + " | ".join(_cell(row[s]) for s in studies) + " |")
    return "\n".join(lines)
