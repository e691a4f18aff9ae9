"""What ``puma-control sweep`` can sweep: named evaluations with their parameters.

A target is an evaluation ``(values, seed) -> metrics`` (see
:mod:`puma_control.sweeps.runner`) and the parameters it takes with their defaults; the
default's type is the parameter's type (a command-line value is converted to it).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from matplotlib.figure import Figure

from puma_control.errors import InvalidInputError, unknown_name
from puma_control.sweeps.table import SweepTable


@dataclass(frozen=True)
class SweepTarget:
    """A sweepable evaluation.

    Attributes:
        name: Command-line name (``computed-torque``).
        summary: One line: what one point runs and what it returns.
        evaluation: Module-level ``evaluation(values, seed) -> {metric: value}``.
        defaults: Parameter name -> default value (its type is the parameter's type).
        default_metric: The metric a figure shows unless told otherwise.
        figures: ``figures(table) -> {file stem: Figure}``: the target's own figures of a
            finished table (beside the generic one), or None.
        report: ``report(table) -> str``: a Markdown summary of a finished table (printed
            and written beside it), or None.
    """

    name: str
    summary: str
    evaluation: Callable[[dict[str, Any], int], Mapping[str, float]]
    defaults: Mapping[str, Any]
    default_metric: str
    figures: Callable[[SweepTable], dict[str, Figure]] | None = None
    report: Callable[[SweepTable], str] | None = None

    def convert(self, name: str, text: str) -> Any:
        """A command-line value of parameter ``name`` in the parameter's type.

        Args:
            name: Parameter name.
            text: The value as typed.
        """
        if name not in self.defaults:
            raise unknown_name(f"parameter of {self.name}", name, list(self.defaults))
        kind = type(self.defaults[name])
        try:
            if kind is bool:
                return {"true": True, "false": False}[text.lower()]
            return kind(text)
        except (KeyError, ValueError):
            raise InvalidInputError(
                f"parameter {name!r} of {self.name} takes {kind.__name__} values, got {text!r}"
            ) from None


def _targets() -> dict[str, SweepTarget]:
    from puma_control.report.studies import (
        adaptive_rate_map,
        claims_monte_carlo,
        hybrid_kdf_map,
        impedance_map,
        tracking_sweep,
    )

    found = [
        SweepTarget(
            "computed-torque",
            "computed torque (planar model) on a plant drawn around the true PUMA: tracking errors",
            tracking_sweep.computed_torque_point,
            tracking_sweep.DEFAULTS,
            "rms_error_joints_rad",
        ),
        SweepTarget(
            "hybrid-kdf-boundary",
            "hybrid control: the K_df stability boundary at a control period, simulated (bisection) and linear model",
            hybrid_kdf_map.kdf_boundary_point,
            hybrid_kdf_map.DEFAULTS,
            "kdf_boundary_Ns_per_m",
            hybrid_kdf_map.map_figures,
        ),
        SweepTarget(
            "adaptive-rate",
            "sliding adaptive control at an adaptation gain P and control period: tracking, predicted omega T",
            adaptive_rate_map.adaptive_point,
            adaptive_rate_map.DEFAULTS,
            "rms_error_joints_rad",
            adaptive_rate_map.map_figures,
        ),
        SweepTarget(
            "impedance-workspace",
            "task-space impedance at a flange position (x, z): Hp_xx, predicted and simulated 20 N step overshoot",
            impedance_map.impedance_point,
            impedance_map.DEFAULTS,
            "overshoot_simulated_percent",
            impedance_map.map_figures,
        ),
        SweepTarget(
            "claims-monte-carlo",
            "the model-mismatch claims (C02, C19, C23, C33) on a plant drawn around the true PUMA: holds or not",
            claims_monte_carlo.mismatch_claims_measurements,
            claims_monte_carlo.DEFAULTS,
            "C19:impedance-wall:displacement_along_push_true_mm",
            claims_monte_carlo.monte_carlo_figures,
            claims_monte_carlo.monte_carlo_summary,
        ),
    ]
    return {target.name: target for target in found}


def sweep_targets() -> dict[str, SweepTarget]:
    """Every sweep target, by name."""
    return _targets()


def get_sweep_target(name: str) -> SweepTarget:
    """The sweep target called ``name``.

    Args:
        name: Target name (see :func:`sweep_targets`).
    """
    targets = _targets()
    if name not in targets:
        raise unknown_name("sweep target", name, list(targets))
    return targets[name]
